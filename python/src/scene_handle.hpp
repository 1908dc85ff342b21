// raypack.Scene's C++ side: the library's Scene behind a lock, so Python
// threads may fill, commit, trace and release it in any interleaving.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <shared_mutex>

#include <raypack/raypack.hpp>

#include "errors.hpp"

namespace raypack::python {

/// Tracing and rendering hold the lock shared (any number at once, with the
/// GIL released); adding, committing and releasing hold it exclusively. Every
/// lock is taken with the GIL released, so a thread waiting for it never
/// blocks the one holding it.
class SceneHandle {
 public:
  SceneHandle() : scene_(std::make_unique<Scene>()) {}

  /// Runs fn(Scene&) -> Status under the exclusive lock, with the GIL released,
  /// and throws the Python exception for a failure.
  template <class Fn>
  void change(const Fn& fn) {
    Status s;
    {
      py::gil_scoped_release nogil;
      std::unique_lock<std::shared_mutex> lock(mutex_);
      s = scene_ ? fn(*scene_) : released_status();
    }
    throw_status(s);
  }

  /// Runs fn(const Scene*) under the shared lock with the GIL released; the
  /// pointer is null once the scene is released.
  template <class Fn>
  auto read(const Fn& fn) const {
    py::gil_scoped_release nogil;
    std::shared_lock<std::shared_mutex> lock(mutex_);
    return fn(static_cast<const Scene*>(scene_.get()));
  }

  /// Frees the scene's memory now; later calls raise NotCommittedError.
  void release() {
    py::gil_scoped_release nogil;
    std::unique_lock<std::shared_mutex> lock(mutex_);
    scene_.reset();
  }

  bool released() const {
    return read([](const Scene* s) { return s == nullptr; });
  }
  bool committed() const {
    return read([](const Scene* s) { return s != nullptr && s->committed(); });
  }
  std::size_t sphere_count() const {
    return read([](const Scene* s) { return s ? s->sphere_count() : std::size_t(0); });
  }
  std::size_t light_count() const {
    return read([](const Scene* s) { return s ? s->light_count() : std::size_t(0); });
  }
  static Status released_status() { return {StatusCode::NotCommitted, "the scene has been released"}; }

 private:
  mutable std::shared_mutex mutex_;
  std::unique_ptr<Scene> scene_;
};

}  // namespace raypack::python
