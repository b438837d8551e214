#include "python/background.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace prism::python {

bool run_in_background(const BackgroundJob& job) {
  std::mutex mutex;
  std::condition_variable cv;
  bool finished = false;
  std::exception_ptr failed;
  bool interrupted = false;
  py::object pending;  // a Python exception raised by the callback or a signal
  py::object pending_type, pending_trace;
  double last_reported = -1;
  std::thread worker([&] {
    try {
      job.work();
    } catch (...) {
      failed = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    cv.notify_all();
  });
  {
    py::gil_scoped_release release;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) break;
      }
      py::gil_scoped_acquire gil;
      if (job.token && job.token->flag.load() && job.stop) job.stop->store(true);
      if (!job.progress.is_none() && job.fraction && !pending_type) {
        const double f = job.fraction->load();
        if (f != last_reported) {
          last_reported = f;
          try {
            py::object r = job.progress(f);
            if (py::isinstance<py::bool_>(r) && !r.cast<bool>() && job.stop) job.stop->store(true);
          } catch (py::error_already_set& e) {
            if (e.matches(PyExc_KeyboardInterrupt) && job.stop) {
              interrupted = true;  // Ctrl-C arrived while the callback ran
            } else {
              pending_type = e.type(), pending = e.value(), pending_trace = e.trace();
            }
            if (job.stop) job.stop->store(true);
          }
        }
      }
      if (!pending_type && PyErr_CheckSignals() != 0) {
        PyObject *t, *v, *tb;
        PyErr_Fetch(&t, &v, &tb);
        if (t && PyErr_GivenExceptionMatches(t, PyExc_KeyboardInterrupt) && job.stop) {
          // Ctrl-C: stop after the current pass and return what is done.
          interrupted = true;
          job.stop->store(true);
          Py_XDECREF(t), Py_XDECREF(v), Py_XDECREF(tb);
        } else {
          pending_type = py::reinterpret_steal<py::object>(t);
          pending = py::reinterpret_steal<py::object>(v);
          pending_trace = py::reinterpret_steal<py::object>(tb);
        }
      }
    }
  }
  worker.join();
  if (pending_type) {
    PyErr_Restore(pending_type.release().ptr(), pending.release().ptr(), pending_trace.release().ptr());
    throw py::error_already_set();
  }
  if (failed) std::rethrow_exception(failed);
  return interrupted;
}

}  // namespace prism::python
