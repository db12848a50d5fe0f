// SPDX-License-Identifier: MIT
// The seam under the V4L2 camera source: the five system calls it makes on a video device. The
// real implementation passes them to the kernel; tests use a fake device with the same ioctl
// semantics (tests/tracker/fake_v4l2_device.h), because the machines that build and test
// gazebank have no V4L2 devices. Calls return what the system calls return and set errno alike.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>

namespace gazebank::tracker {

class V4l2Device {
 public:
  virtual ~V4l2Device() = default;
  virtual int Open(const std::string& path) = 0;  // 0 or -1 with errno (ENOENT, EBUSY, ...)
  virtual int Ioctl(unsigned long request, void* arg) = 0;
  virtual void* Mmap(size_t length, off_t offset) = 0;  // MAP_FAILED on error
  virtual int Munmap(void* address, size_t length) = 0;
  // Waits for a filled buffer: > 0 ready (or an error to collect with DQBUF), 0 timeout, -1 error.
  virtual int Poll(int timeout_ms) = 0;
  virtual void Close() = 0;
};

// The kernel's V4L2 (open O_RDWR | O_NONBLOCK, ioctl, mmap, poll).
std::unique_ptr<V4l2Device> MakeKernelV4l2Device();

}  // namespace gazebank::tracker
