// SPDX-License-Identifier: MIT
#include "tracker/outputs/publisher.h"

#include <zmq.hpp>

#include <fmt/format.h>

#include "tracker/outputs/track_outputs.h"

namespace gazebank::tracker {

nlohmann::json GazeMessage(const GazeResult& result) {
  nlohmann::json j = JsonFrame(result);
  j["format"] = "gazebank-gaze";
  j["version"] = kGazeMessageVersion;
  return j;
}

struct GazePublisher::Impl {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::pub};
};

GazePublisher::GazePublisher(std::unique_ptr<Impl> impl, std::string endpoint)
    : impl_(std::move(impl)), endpoint_(std::move(endpoint)) {}

GazePublisher::~GazePublisher() = default;

StatusOr<std::unique_ptr<GazePublisher>> GazePublisher::Bind(const std::string& endpoint) {
  auto impl = std::make_unique<Impl>();
  try {
    impl->socket.set(zmq::sockopt::sndhwm, kSendHighWaterMark);
    impl->socket.set(zmq::sockopt::linger, kLingerMs);
    impl->socket.bind(endpoint);
  } catch (const zmq::error_t& e) {
    return Status::Error(fmt::format("--publish {}: {}", endpoint, e.what()));
  }
  return std::unique_ptr<GazePublisher>(new GazePublisher(std::move(impl), endpoint));
}

void GazePublisher::Publish(const GazeResult& result) {
  const std::string text = std::string(kGazeTopic) + " " + GazeMessage(result).dump();
  try {
    const auto n = impl_->socket.send(zmq::buffer(text), zmq::send_flags::dontwait);
    if (n)
      ++sent_;
    else
      ++dropped_;
  } catch (const zmq::error_t&) {
    ++dropped_;
  }
}

struct GazeSubscriber::Impl {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::sub};
};

GazeSubscriber::GazeSubscriber(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GazeSubscriber::~GazeSubscriber() = default;

StatusOr<std::unique_ptr<GazeSubscriber>> GazeSubscriber::Connect(const std::string& endpoint,
                                                                  bool newest_only) {
  auto impl = std::make_unique<Impl>();
  try {
    if (newest_only) impl->socket.set(zmq::sockopt::conflate, 1);
    impl->socket.set(zmq::sockopt::subscribe, kGazeTopic);
    impl->socket.set(zmq::sockopt::linger, 0);
    impl->socket.connect(endpoint);
  } catch (const zmq::error_t& e) {
    return Status::Error(fmt::format("{}: {}", endpoint, e.what()));
  }
  return std::unique_ptr<GazeSubscriber>(new GazeSubscriber(std::move(impl)));
}

StatusOr<std::optional<nlohmann::json>> GazeSubscriber::Receive(int timeout_ms) {
  zmq::message_t m;
  try {
    impl_->socket.set(zmq::sockopt::rcvtimeo, timeout_ms);
    if (!impl_->socket.recv(m)) return std::optional<nlohmann::json>();
  } catch (const zmq::error_t& e) {
    return Status::Error(fmt::format("receiving: {}", e.what()));
  }
  const std::string_view text(static_cast<const char*>(m.data()), m.size());
  const std::string prefix = std::string(kGazeTopic) + " ";
  if (text.substr(0, prefix.size()) != prefix)
    return Status::Error("a message without the \"gaze \" prefix");
  auto j = nlohmann::json::parse(text.substr(prefix.size()), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "gazebank-gaze")
    return Status::Error("a message that is not a gazebank-gaze JSON object");
  return std::optional<nlohmann::json>(std::move(j));
}

}  // namespace gazebank::tracker
