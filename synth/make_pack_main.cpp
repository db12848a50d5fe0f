// SPDX-License-Identifier: MIT
// gazebank-make-pack: writes the built-in eye model pack (the build runs it into
// build/packs/builtin). argv is parsed here only; the generator is builtin_pack.cpp.
#include <CLI/CLI.hpp>

#include <chrono>

#include "core/exit_code.h"
#include "core/log.h"
#include "core/version.h"
#include "synth/builtin_pack.h"

int main(int argc, char** argv) {
  using namespace gazebank;
  CLI::App app{"Generate gazebank's built-in eye model pack (no downloaded assets needed)"};
  app.set_version_flag("--version", "gazebank-make-pack " + gazebank::GazebankVersion());
  std::string out;
  synth::BuiltinPackOptions o;
  app.add_option("--out", out, "pack folder to write")->required();
  app.add_option("--seed", o.seed, "seed of the anatomy draws and texture noise");
  app.add_option("--shapes", o.training_shapes, "eye regions the PCA is fitted to")
      ->check(CLI::Range(10, 100000));
  app.add_option("--skin-size", o.skin_size, "skin texture side in texels")
      ->check(CLI::Range(64, 4096));
  app.add_option("--iris-size", o.iris_size, "eyeball texture side in texels")
      ->check(CLI::Range(64, 4096));
  CLI11_PARSE(app, argc, argv);
  const auto t0 = std::chrono::steady_clock::now();
  auto r = synth::WriteBuiltinPack(out, o);
  if (!r.ok()) return Fail(r.status());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  GB_LOG_INFO(
      "built-in pack v{} written to {} in {:.1f} s: {} vertices, {} triangles, {} shape "
      "components ({:.2f}% of variance), {} skins, {} irises, content {}",
      synth::kBuiltinPackVersion, out, s, r->vertices, r->triangles, r->components,
      100 * r->variance_explained, r->skins, r->irises, r->content_hash);
  return kExitOk;
}
