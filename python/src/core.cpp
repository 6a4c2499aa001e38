// guideway._core: the engine's C++ core for Python (pybind11). The pure-Python package
// (python/guideway/__init__.py) wraps these functions; everything here calls the same core
// functions as the CLI: case_spec_from_assignments + complete_parameters + run_case
// (`guideway case`), run_batch on the sweep's pool (`guideway.cases`), run_job (`guideway run`).
//
// The GIL is released while the engine computes. Long calls (cases, run) compute on a helper
// thread while the calling thread waits, checking for signals (Ctrl-C raises KeyboardInterrupt
// here: the sweep is asked to stop, running cases finish, the journal is flushed, then the
// exception propagates) and calling the Python progress callback between waits.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <map>
#include <memory>
#include <unordered_map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "guideway/batch.h"
#include "guideway/case_input.h"
#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/params.h"
#include "guideway/run_job.h"
#include "guideway/study.h"
#include "guideway/units.h"
#include "guideway/version.h"

namespace py = pybind11;
using namespace guideway;

namespace {

// The exception classes of guideway/errors.py, set once by the package (_set_error_classes).
struct ErrorClasses {
  py::object job_error;      // JobError(ValueError): message, key, diagnostics
  py::object case_error;     // CaseError(RuntimeError): a case that failed
  py::object storage_error;  // StorageError(OSError): I/O (the CLI's exit 3)
};
ErrorClasses* g_errors = nullptr;  // leaked on purpose: lives until the interpreter ends
PyObject* g_outputs_class = nullptr;  // guideway.Outputs (a Mapping with __slots__), owned

[[noreturn]] void raise_python(const py::object& cls, py::object instance) {
  PyErr_SetObject(cls.ptr(), instance.ptr());
  throw py::error_already_set();
}

// Runs `body` (which throws engine exceptions) and turns those into the package's exceptions,
// with the CLI's messages (main.cpp): "KEY: MESSAGE" for a bad parameter, the diagnostics lines
// of a job file, the message of a usage or I/O error.
template <class Body>
auto translating(Body&& body) -> decltype(body()) {
  if (g_errors == nullptr) throw std::runtime_error("guideway._core: import the guideway package");
  std::optional<std::pair<py::object, py::object>> error;  // (class, instance)
  try {
    return body();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const ParamError& e) {
    error.emplace(g_errors->job_error,
                  g_errors->job_error(e.key() + ": " + e.what(), py::arg("key") = e.key()));
  } catch (const JobError& e) {
    std::string text;
    py::list diagnostics;
    for (const auto& d : e.diagnostics()) {
      text += (text.empty() ? "" : "\n") + d.to_string();
      diagnostics.append(d.to_string());
    }
    py::object key = e.diagnostics().empty() ? py::object(py::none())
                                             : py::object(py::str(e.diagnostics().front().key));
    error.emplace(g_errors->job_error, g_errors->job_error(text, py::arg("key") = key,
                                                           py::arg("diagnostics") = diagnostics));
  } catch (const UsageError& e) {
    error.emplace(g_errors->job_error, g_errors->job_error(std::string(e.what())));
  } catch (const UnitError& e) {
    error.emplace(g_errors->job_error, g_errors->job_error(std::string(e.what())));
  } catch (const IoError& e) {
    error.emplace(g_errors->storage_error, g_errors->storage_error(std::string(e.what())));
  }
  raise_python(error->first, error->second);
}

// A str as UTF-8 (the C API directly: this runs for every key of every case of guideway.cases).
std::string utf8(PyObject* o) {
  if (!PyUnicode_Check(o)) return py::reinterpret_borrow<py::object>(o).cast<std::string>();
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(o, &size);
  if (data == nullptr) throw py::error_already_set();
  return std::string(data, static_cast<std::size_t>(size));
}

std::vector<Assignment> to_assignments(const py::list& pairs) {
  std::vector<Assignment> out;
  out.reserve(pairs.size());
  for (const py::handle item : pairs) {
    if (PyTuple_Check(item.ptr()) && PyTuple_GET_SIZE(item.ptr()) == 2) {
      out.emplace_back(utf8(PyTuple_GET_ITEM(item.ptr(), 0)), utf8(PyTuple_GET_ITEM(item.ptr(), 1)));
      continue;
    }
    const auto t = py::reinterpret_borrow<py::tuple>(item);
    out.emplace_back(t[0].cast<std::string>(), t[1].cast<std::string>());
  }
  return out;
}

// A new float64 NumPy array holding `v` (numpy's C API through pybind11's table: no shape
// vectors or dtype objects built per call; a result holds about 25 of them).
py::object new_array(const std::vector<double>& v) {
  auto& api = py::detail::npy_api::get();
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);  // stolen below
  Py_intptr_t dims[1] = {static_cast<Py_intptr_t>(v.size())};
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, 1, dims, nullptr, nullptr, 0, nullptr);
  if (a == nullptr) throw py::error_already_set();
  if (!v.empty()) std::memcpy(py::detail::array_proxy(a)->data, v.data(), v.size() * sizeof(double));
  return py::reinterpret_steal<py::object>(a);
}

py::object values_to_python(const std::vector<double>& v, bool scalar) {
  if (scalar && v.size() == 1) return py::reinterpret_steal<py::object>(PyFloat_FromDouble(v[0]));
  return new_array(v);
}

// The catalogue's names as Python strings, made once per study (interned: dict keys hash once).
const std::vector<py::object>& catalogue_keys(const std::vector<OutputInfo>& catalogue) {
  static std::map<const void*, std::vector<py::object>>* keys = new std::map<const void*, std::vector<py::object>>;
  auto it = keys->find(&catalogue);
  if (it != keys->end() && it->second.size() == catalogue.size()) return it->second;
  std::vector<py::object> names;
  for (const OutputInfo& info : catalogue) {
    PyObject* s = PyUnicode_FromStringAndSize(info.name.data(), static_cast<Py_ssize_t>(info.name.size()));
    if (s == nullptr) throw py::error_already_set();
    PyUnicode_InternInPlace(&s);
    names.push_back(py::reinterpret_steal<py::object>(s));
  }
  return (*keys)[&catalogue] = std::move(names);
}

// The outputs of one finished case as the engine made them, for guideway.Outputs (a Mapping in
// guideway/__init__.py) to convert one at a time when it is read: building ~65 floats and ~25
// NumPy arrays per case up front was most of what guideway.cases added per case (docs/python.md).
// Names in catalogue order (then any extras, as `case --json` prints them); a value converts as
// before: scalars as floats, harmonic/span/station/support outputs as NumPy arrays.
struct RawOutputs {
  std::shared_ptr<const CaseResult> result;
  const std::vector<OutputInfo>* catalogue = nullptr;

  static const std::unordered_map<std::string, const OutputInfo*>& index(
      const std::vector<OutputInfo>& catalogue) {
    using Index = std::unordered_map<std::string, const OutputInfo*>;
    static auto* by_catalogue = new std::map<const void*, Index>;  // leaked with the process
    const auto found = by_catalogue->find(&catalogue);
    if (found != by_catalogue->end()) return found->second;
    Index m;
    for (const OutputInfo& info : catalogue) m.emplace(info.name, &info);  // the first of a name
    return by_catalogue->emplace(&catalogue, std::move(m)).first->second;
  }

  py::tuple names() const {
    const auto& keys = catalogue_keys(*catalogue);
    std::vector<PyObject*> present;
    present.reserve(result->outputs.size());
    for (std::size_t i = 0; i < catalogue->size(); ++i)
      if (result->outputs.count((*catalogue)[i].name) != 0) present.push_back(keys[i].ptr());
    py::list extras;
    if (present.size() != result->outputs.size()) {
      const auto& idx = index(*catalogue);
      for (const auto& entry : result->outputs)
        if (idx.count(entry.first) == 0) extras.append(py::str(entry.first));
    }
    py::tuple out(present.size() + extras.size());
    for (std::size_t i = 0; i < present.size(); ++i) {
      Py_INCREF(present[i]);
      PyTuple_SET_ITEM(out.ptr(), static_cast<Py_ssize_t>(i), present[i]);
    }
    for (std::size_t j = 0; j < extras.size(); ++j)
      PyTuple_SET_ITEM(out.ptr(), static_cast<Py_ssize_t>(present.size() + j),
                       py::object(extras[j]).release().ptr());
    return out;
  }

  bool has(const py::handle& name) const {
    if (!PyUnicode_Check(name.ptr())) return false;
    return result->outputs.count(name.cast<std::string>()) != 0;
  }

  py::object get(const py::handle& name) const {
    if (!PyUnicode_Check(name.ptr())) throw py::key_error(py::repr(name).cast<std::string>());
    const std::string key = name.cast<std::string>();
    const auto it = result->outputs.find(key);
    if (it == result->outputs.end()) throw py::key_error(key);
    const auto& idx = index(*catalogue);
    const auto info = idx.find(key);
    const bool scalar = info == idx.end() || info->second->trailing == Trailing::None;
    return values_to_python(it->second, scalar);
  }

  std::size_t size() const { return result->outputs.size(); }

  // Every value at once, as a plain dict in names() order (what reading them all costs least).
  py::dict to_dict() const {
    py::dict out;
    const auto& keys = catalogue_keys(*catalogue);
    std::size_t listed = 0;
    for (std::size_t i = 0; i < catalogue->size(); ++i) {
      const OutputInfo& info = (*catalogue)[i];
      const auto it = result->outputs.find(info.name);
      if (it == result->outputs.end()) continue;
      ++listed;
      const py::object value = values_to_python(it->second, info.trailing == Trailing::None);
      if (PyDict_SetItem(out.ptr(), keys[i].ptr(), value.ptr()) != 0) throw py::error_already_set();
    }
    if (listed != result->outputs.size()) {
      const auto& idx = index(*catalogue);
      for (const auto& [name, values] : result->outputs)
        if (idx.count(name) == 0) out[py::str(name)] = values_to_python(values, true);
    }
    return out;
  }
};

py::dict params_to_python(const ParamSet& params) {
  py::dict out;
  for (const auto& [key, value] : params) {
    if (const double* d = std::get_if<double>(&value)) out[py::str(key)] = py::float_(*d);
    else out[py::str(key)] = py::str(std::get<std::string>(value));
  }
  return out;
}

void set_attr(PyObject* o, const char* name, PyObject* value) {
  if (PyObject_SetAttrString(o, name, value) != 0) throw py::error_already_set();
}

// A finished case for Python: its Outputs (guideway/__init__.py) with study, solver (the one
// that ran), histories (dict of arrays or None) and params (completed parameters or None).
py::object result_to_python(const CaseSpec& spec, std::shared_ptr<const CaseResult> r,
                            py::object params = py::none()) {
  py::object out = py::reinterpret_steal<py::object>(PyObject_CallNoArgs(g_outputs_class));
  if (!out) throw py::error_already_set();
  py::object histories = py::none();
  if (!r->histories.empty()) {
    py::dict h;
    for (const auto& [name, values] : r->histories) h[py::str(name)] = values_to_python(values, false);
    histories = h;
  }
  set_attr(out.ptr(), "study", py::str(spec.study).ptr());
  set_attr(out.ptr(), "solver", py::str(r->solver_used.empty() ? spec.solver : r->solver_used).ptr());
  set_attr(out.ptr(), "histories", histories.ptr());
  set_attr(out.ptr(), "params", params.ptr());
  const std::vector<OutputInfo>* catalogue = &outputs_for(spec.study);
  py::object raw = py::cast(RawOutputs{std::move(r), catalogue});
  set_attr(out.ptr(), "_raw", raw.ptr());
  return out;
}

// `guideway case`: read, complete (bad input raises before anything runs), run. `Compute` does
// the engine's part (compute_case; the overhead probe substitutes a stored result).
template <class Compute>
py::object run_one_with(const py::list& pairs, bool si, bool histories, bool with_params,
                       Compute&& compute) {
  return translating([&] {
    const std::vector<Assignment> assignments = to_assignments(pairs);
    const CaseSpec* spec = nullptr;
    const ParamSet* completed = nullptr;
    std::shared_ptr<const CaseResult> r;
    {
      py::gil_scoped_release nogil;
      compute(assignments, si, histories, spec, completed, r);
    }
    if (r->status != CaseStatus::Done) raise_python(g_errors->case_error, g_errors->case_error(r->error));
    return result_to_python(*spec, std::move(r), with_params ? py::object(params_to_python(*completed)) : py::none());
  });
}

// What `guideway case` computes (cmd_case.cpp): the spec read, its completed parameters, the run.
struct CaseWork {
  CaseSpec spec;
  ParamSet completed;
  CaseResult result;
  void compute(const std::vector<Assignment>& assignments, bool si, bool histories) {
    spec = case_spec_from_assignments(assignments, si ? BareNumbers::SI : BareNumbers::Reject);
    spec.histories = histories;
    completed = complete_parameters(spec.study, spec.solver, spec.params);
    result = run_case(spec);
  }
};

py::object run_one(const py::list& pairs, bool si, bool histories, bool with_params) {
  CaseWork work;
  return run_one_with(pairs, si, histories, with_params,
                      [&](const std::vector<Assignment>& a, bool s, bool h, const CaseSpec*& spec,
                          const ParamSet*& completed, std::shared_ptr<const CaseResult>& r) {
                        work.compute(a, s, h);
                        spec = &work.spec;
                        completed = &work.completed;
                        r = std::make_shared<const CaseResult>(std::move(work.result));
                      });
}

// The overhead probe (bench/bench_python.py): everything guideway.case does except the engine's
// work, which is done once and its result reused. Not for use.
CaseWork& probe_cache() {
  static CaseWork* cache = nullptr;  // leaked with the process
  return cache != nullptr ? *cache : *(cache = new CaseWork);
}
bool g_probe_ready = false;
// The stored result, shared without copying (the real path moves each result into its own).
std::shared_ptr<const CaseResult> probe_result() {
  return std::shared_ptr<const CaseResult>(std::shared_ptr<void>(), &probe_cache().result);
}

py::object probe_one(const py::list& pairs, bool si, bool histories, bool with_params) {
  return run_one_with(pairs, si, histories, with_params,
                      [&](const std::vector<Assignment>& a, bool s, bool h, const CaseSpec*& spec,
                          const ParamSet*& completed, std::shared_ptr<const CaseResult>& r) {
                        CaseWork& w = probe_cache();
                        if (!g_probe_ready) w.compute(a, s, h);
                        g_probe_ready = true;
                        spec = &w.spec;
                        completed = &w.completed;
                        r = probe_result();
                      });
}

// Runs `work` on a helper thread without the GIL; meanwhile the calling thread wakes every
// `poll_ms`, calls `poll` (with the GIL) and checks for signals. A KeyboardInterrupt (or an
// exception from `poll`) sets `stop`, waits for `work` to return, then propagates.
template <class Work, class Poll>
void interruptible(std::atomic<bool>& stop, Work&& work, Poll&& poll, int poll_ms = 50) {
  std::mutex m;
  std::condition_variable cv;
  bool finished = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    finished = true;
    cv.notify_all();
  });
  std::optional<py::error_already_set> python_error;
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release nogil;
      std::unique_lock<std::mutex> lock(m);
      done = cv.wait_for(lock, std::chrono::milliseconds(poll_ms), [&] { return finished; });
    }
    if (done) break;
    if (python_error) continue;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      poll();
    } catch (py::error_already_set& e) {
      python_error.emplace(std::move(e));
      stop = true;
    }
  }
  {
    py::gil_scoped_release nogil;
    worker.join();
  }
  if (python_error) throw std::move(*python_error);
  if (failure) std::rethrow_exception(failure);
}

// `guideway.cases`: every case read and completed first (the first bad one raises, naming its
// index and key), then run on the pool; results in order. `probe`: the engine's part skipped,
// every result the stored one of probe_one (the overhead probe of bench/bench_python.py).
py::tuple run_many_with(const py::list& cases, int jobs, bool probe) {
  return translating([&] {
    std::vector<BatchCase> batch;
    batch.reserve(cases.size());
    for (const py::handle item : cases) {
      const auto t = py::reinterpret_borrow<py::tuple>(item);  // (pairs, si, histories)
      if (!PyTuple_Check(t.ptr()) || PyTuple_GET_SIZE(t.ptr()) != 3)
        throw py::type_error("run_cases: expected (pairs, si, histories) tuples");
      BatchCase c;
      c.assignments = to_assignments(py::reinterpret_borrow<py::list>(PyTuple_GET_ITEM(t.ptr(), 0)));
      c.bare = PyTuple_GET_ITEM(t.ptr(), 1) == Py_True ? BareNumbers::SI : BareNumbers::Reject;
      c.histories = PyTuple_GET_ITEM(t.ptr(), 2) == Py_True;
      batch.push_back(std::move(c));
    }
    check_jobs(jobs);
    std::vector<CaseSpec> specs;
    std::optional<BatchProblem> problem;
    std::vector<CaseResult> results;
    std::atomic<bool> stop{false};
    interruptible(
        stop,
        [&] {
          if (probe) return;
          problem = prepare_batch(batch, jobs, specs);
          if (!problem) results = run_batch(specs, jobs, &stop);
        },
        [] {});
    if (problem) {
      const std::string text = "case " + std::to_string(problem->index) + ": " + problem->key +
                               ": " + problem->message;
      raise_python(g_errors->job_error,
                   g_errors->job_error(text, py::arg("key") = problem->key,
                                       py::arg("index") = problem->index));
    }
    // (outputs in order, None where a case failed; [(index, message)] of the failed cases)
    py::list out(probe ? batch.size() : results.size());
    py::list failures;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const CaseSpec& spec = probe ? probe_cache().spec : specs[i];
      CaseResult& r = probe ? probe_cache().result : results[i];
      if (r.status == CaseStatus::Done) {
        auto shared = probe ? probe_result() : std::make_shared<const CaseResult>(std::move(r));
        PyList_SET_ITEM(out.ptr(), static_cast<Py_ssize_t>(i),
                        result_to_python(spec, std::move(shared)).release().ptr());
      } else {
        PyList_SET_ITEM(out.ptr(), static_cast<Py_ssize_t>(i), py::none().release().ptr());
        failures.append(py::make_tuple(i, r.status == CaseStatus::Pending ? "not run" : r.error));
      }
    }
    return py::make_tuple(out, failures);
  });
}

py::tuple run_many(const py::list& cases, int jobs) { return run_many_with(cases, jobs, false); }

// `guideway.run`: run_job with the Python progress callback(finished, failed, planned).
py::tuple run_sweep_py(const std::string& job_path, const std::optional<std::string>& job_text,
                       const std::string& output, int jobs, bool fresh, bool retry_failed,
                       bool force, const std::string& shard, bool si, long long max_cases,
                       double max_memory, const py::object& progress) {
  return translating([&] {
    // As the CLI's --max-cases and --max-memory (hostile-input review: -1 was a pybind TypeError
    // listing the signature, NaN meant no limit).
    if (max_cases < 1)
      throw ParamError("max_cases", "expected a number of cases >= 1, got " +
                                        std::to_string(max_cases));
    if (!(max_memory >= 0) || !std::isfinite(max_memory))
      throw ParamError("max_memory", "expected a size in bytes > 0 (or None for the "
                                     "default 16 GB), got " + std::to_string(max_memory));
    RunRequest request;
    request.job_path = job_path;
    request.job_text = job_text;
    request.limits.max_cases = static_cast<std::size_t>(max_cases);
    if (max_memory > 0) request.limits.max_memory = max_memory;
    request.bare = si ? BareNumbers::SI : BareNumbers::Reject;
    request.jobs = jobs;
    request.output = output;
    request.shard = shard;
    request.fresh = fresh;
    request.retry_failed = retry_failed;
    request.force = force;
    request.quiet = true;
    request.progress = false;
    std::atomic<bool> stop{false};
    request.stop = &stop;
    // The first call (before any case: what earlier runs finished) is always reported first;
    // then the counts as they stand at each wake-up, and the final count.
    std::atomic<std::size_t> finished{0}, failed{0}, planned{0};
    std::atomic<std::size_t> first_finished{0}, first_failed{0};
    std::atomic<bool> started{false};
    request.on_progress = [&](std::size_t f, std::size_t x, std::size_t p) {
      if (!started) {
        first_finished = f;
        first_failed = x;
      }
      finished = f;
      failed = x;
      planned = p;
      started = true;
    };
    std::size_t shown = static_cast<std::size_t>(-1);
    auto report = [&] {
      if (progress.is_none() || !started) return;
      if (shown == static_cast<std::size_t>(-1)) {
        shown = first_finished.load();
        progress(shown, first_failed.load(), planned.load());
      }
      const std::size_t f = finished.load();
      if (f == shown) return;
      shown = f;
      progress(f, failed.load(), planned.load());
    };
    RunOutcome outcome;
    interruptible(stop, [&] { outcome = run_job(request); }, report);
    report();  // the final count
    const SweepSummary& s = outcome.summary;
    py::dict summary;
    summary["planned"] = s.planned;
    summary["done"] = s.done;
    summary["failed"] = s.failed;
    summary["pending"] = s.pending;
    summary["computed"] = s.computed;
    summary["interrupted"] = s.interrupted;
    summary["exit_code"] = s.exit_code();
    summary["line"] = s.line();
    return py::make_tuple(outcome.output.string(), summary);
  });
}

// --- benchmarks (bench/bench_python.py): the same C++ work without Python in between.

// Seconds per case of `guideway case`'s C++ path (read, complete, run) repeated n times.
double time_case_cpp(const py::list& pairs, bool si, int repeats) {
  return translating([&] {
    const std::vector<Assignment> assignments = to_assignments(pairs);
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < repeats; ++i) {
      CaseSpec spec = case_spec_from_assignments(assignments, si ? BareNumbers::SI : BareNumbers::Reject);
      const ParamSet completed = complete_parameters(spec.study, spec.solver, spec.params);
      const CaseResult r = run_case(spec);
      if (r.status != CaseStatus::Done) throw UsageError("bench case failed: " + r.error);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
  });
}

// Seconds of prepare_batch + run_batch for these cases on `jobs` workers (inputs converted first).
double time_batch_cpp(const py::list& cases, int jobs) {
  return translating([&] {
    std::vector<BatchCase> batch;
    for (const py::handle item : cases) {
      const auto t = py::reinterpret_borrow<py::tuple>(item);
      BatchCase c;
      c.assignments = to_assignments(py::reinterpret_borrow<py::list>(t[0]));
      c.bare = t[1].cast<bool>() ? BareNumbers::SI : BareNumbers::Reject;
      c.histories = t[2].cast<bool>();
      batch.push_back(std::move(c));
    }
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<CaseSpec> specs;
    if (auto p = prepare_batch(batch, jobs, specs)) throw ParamError(p->key, p->message);
    const auto results = run_batch(specs, jobs);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
}

const char* trailing_name(Trailing t) {
  switch (t) {
    case Trailing::None: return "";
    case Trailing::Harmonic: return "harmonic";
    case Trailing::Span: return "span";
    case Trailing::Station: return "station";
    case Trailing::Support: return "support";
  }
  return "";
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "guideway's C++ engine (pybind11); use the guideway package, not this module";
  py::class_<RawOutputs>(m, "_RawOutputs", "one case's outputs as the engine made them (guideway.Outputs reads them)")
      .def("names", &RawOutputs::names)
      .def("has", &RawOutputs::has)
      .def("get", &RawOutputs::get)
      .def("__len__", &RawOutputs::size)
      .def("to_dict", &RawOutputs::to_dict);
  m.def("_set_outputs_class", [](py::object cls) {
    Py_XDECREF(g_outputs_class);
    g_outputs_class = cls.release().ptr();
  });
  m.def("_set_error_classes", [](py::object job, py::object case_error, py::object storage) {
    if (g_errors == nullptr) g_errors = new ErrorClasses;
    g_errors->job_error = std::move(job);
    g_errors->case_error = std::move(case_error);
    g_errors->storage_error = std::move(storage);
  });
  m.def("run_case", &run_one, py::arg("pairs"), py::arg("si"), py::arg("histories"),
        py::arg("with_params"));
  m.def("run_cases", &run_many, py::arg("cases"), py::arg("jobs"));
  m.def("run_job", &run_sweep_py, py::arg("job_path"), py::arg("job_text"), py::arg("output"),
        py::arg("jobs"), py::arg("fresh"), py::arg("retry_failed"), py::arg("force"),
        py::arg("shard"), py::arg("si"), py::arg("max_cases"), py::arg("max_memory"),
        py::arg("progress"));
  m.def("_time_case_cpp", &time_case_cpp, py::arg("pairs"), py::arg("si"), py::arg("repeats"));
  m.def("_time_batch_cpp", &time_batch_cpp, py::arg("cases"), py::arg("jobs"));
  m.def("_probe_case", &probe_one, py::arg("pairs"), py::arg("si"), py::arg("histories"),
        py::arg("with_params"));
  m.def("_probe_cases", [](const py::list& cases, int jobs) {
    if (!g_probe_ready) throw std::runtime_error("_probe_cases: call _probe_case first");
    return run_many_with(cases, jobs, true);
  }, py::arg("cases"), py::arg("jobs"));
  m.def("outputs", [](const std::string& study) {
    if (study != "response" && study != "design")  // outputs_for gave the response catalogue
      translating([&] {
        throw ParamError("study", "study must be response or design, got '" + study + "'");
      });
    py::list out;
    for (const OutputInfo& o : outputs_for(study)) {
      py::dict d;
      d["name"] = o.name;
      d["units"] = o.units;
      d["long_name"] = o.long_name;
      d["trailing"] = trailing_name(o.trailing);
      d["coupled_only"] = o.coupled_only;
      out.append(d);
    }
    return out;
  }, py::arg("study"));
  m.def("catalogue_json", &catalogue_json);
  // The unit table of units.h: quantity name -> (SI unit, {symbol: SI value of one symbol}).
  m.def("unit_table", [] {
    py::dict out;
    for (int q = 0; q <= static_cast<int>(Quantity::Text); ++q) {
      const auto quantity = static_cast<Quantity>(q);
      if (!is_dimensional(quantity)) continue;
      py::dict units;
      for (const std::string& s : unit_symbols(quantity)) units[py::str(s)] = to_si(1.0, s, quantity);
      out[py::str(std::string(quantity_name(quantity)))] =
          py::make_tuple(std::string(si_unit(quantity)), units);
    }
    return out;
  });
  // Quantity name of a parameter ("a length", ...), or None for an unknown key.
  m.def("quantity_of", [](const std::string& key) -> py::object {
    const ParamInfo* info = find_parameter(key);
    if (info == nullptr) return py::none();
    return py::str(std::string(quantity_name(info->quantity)));
  });
  // SI value of a value of `key` as a job file writes it ("100 ft"); JobError as the engine says.
  m.def("parse_value", [](const std::string& key, const std::string& text, bool si) {
    return translating([&]() -> py::object {
      const ParamValue v = parse_parameter_value(key, text, si ? BareNumbers::SI : BareNumbers::Reject);
      if (const double* d = std::get_if<double>(&v)) return py::float_(*d);
      return py::str(std::get<std::string>(v));
    });
  }, py::arg("key"), py::arg("text"), py::arg("si") = false);
  // to_display of units.h: (value, unit) in system "si" or "us".
  m.def("to_display", [](double v, const std::string& si, const std::string& system) {
    const DisplayValue d = to_display(v, si, system);
    return py::make_tuple(d.value, d.unit);
  });
  m.attr("version") = std::string(engine_version());
  m.attr("git_commit") = std::string(git_commit());
  m.attr("standard_gravity") = kStandardGravity;
}
