#pragma once
// Pickle support shared by the binding files. Plain option/record structs are pickled
// generically over the properties their Python class binds, so a field added with
// def_readwrite (or def_readonly plus a setter in the record's table) travels without
// further code; tests/python/test_pickle.py fails when a bound field is missing from a state.

#include <pybind11/pybind11.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "convert.hpp"
#include "directik/error.hpp"

namespace directik::bindings {

namespace py = pybind11;

/// An array entry of a pickle state: real numbers of exactly the given shape (-1: any extent);
/// InvalidArgument naming `what` otherwise (a tampered state must not reach a fixed-size read).
inline DoubleArray state_array(py::handle value, const char* what, std::initializer_list<py::ssize_t> shape) {
  DoubleArray a = to_double_array(value, what, "an array");
  check_shape(what, a, shape);
  return a;
}

/// Names of the instance properties (def_readwrite, def_readonly, def_property...) that the
/// Python class `type` defines itself, in the class dictionary's order; writable_only keeps
/// those with a setter.
inline std::vector<std::string> bound_properties(py::handle type, bool writable_only) {
  std::vector<std::string> names;
  for (auto item : py::reinterpret_borrow<py::dict>(type.attr("__dict__").attr("copy")())) {
    py::handle value = item.second;
    if (!PyObject_TypeCheck(value.ptr(), &PyProperty_Type)) continue;
    if (writable_only && value.attr("fset").is_none()) continue;
    names.push_back(py::str(item.first));
  }
  return names;
}

/// State of a record: {property name: value} over every property the class `type` binds.
inline py::dict property_state(const py::object& self, py::handle type, bool writable_only) {
  py::dict state;
  for (const std::string& name : bound_properties(type, writable_only)) {
    state[py::str(name)] = self.attr(name.c_str());
  }
  return state;
}

/// Checks that a pickle state is a dict (TypeError otherwise) and returns it.
inline py::dict state_dict(const py::object& state, const char* what) {
  if (!py::isinstance<py::dict>(state)) {
    throw py::type_error(std::string(what) + " pickle state: expected a dict, got " +
                         std::string(py::str(py::type::handle_of(state).attr("__name__"))));
  }
  return py::reinterpret_borrow<py::dict>(state);
}

/// The tuple a __setstate__ received, of exactly `size` entries (TypeError / InvalidArgument otherwise).
/// A text field of a pickle state: a Python str (bytes, whose text may not be UTF-8 and would then
/// fail every later read of the name, are refused), as UTF-8.
inline std::string state_string(py::handle value, const std::string& what) {
  if (!py::isinstance<py::str>(value)) {
    throw InvalidArgument(what + " pickle state: expected a str, got " +
                          py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  }
  try {
    return value.cast<std::string>();
  } catch (const std::exception&) {  // a str with lone surrogates has no UTF-8 form (cast_error)
    throw InvalidArgument(what + " pickle state: expected text that UTF-8 can hold, got " + py::repr(value).cast<std::string>());
  }
}

/// A list of text fields (state_string each).
inline std::vector<std::string> state_strings(py::handle value, const std::string& what) {
  if (!py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value)) {
    throw InvalidArgument(what + " pickle state: expected a list of str, got " +
                          py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  }
  std::vector<std::string> out;
  for (py::handle item : value) out.push_back(state_string(item, what));
  return out;
}

inline py::tuple check_tuple(const py::object& state, std::size_t size, const char* what) {
  if (!py::isinstance<py::tuple>(state)) {
    throw py::type_error(std::string(what) + " pickle state: expected a tuple, got " +
                         std::string(py::str(py::type::handle_of(state).attr("__name__"))));
  }
  auto t = py::reinterpret_borrow<py::tuple>(state);
  if (t.size() != size) {
    throw InvalidArgument(std::string(what) + " pickle state: expected " + std::to_string(size) + " entries, got " +
                          std::to_string(t.size()));
  }
  return t;
}

/// A __setstate__ body whose state entries of the wrong type (pybind11's cast_error: a bare
/// RuntimeError naming neither the class nor the entry) raise InvalidArgument naming the class.
template <typename F>
auto typed_state(const char* what, F body) {
  return [what, body](const py::object& state) {
    try {
      return body(state);
    } catch (const py::cast_error& e) {
      throw InvalidArgument(std::string(what) + " pickle state: expected the state directik wrote, got an entry of " +
                            "the wrong type (" + e.what() + ")");
    }
  };
}

/// py::pickle for a default-constructible struct whose fields are all bound with
/// def_readwrite: the state is {name: value} over the writable properties; unpickling starts
/// from a default-constructed T and sets each name (a name the class does not bind raises
/// InvalidArgumentError; a name missing from the state keeps its default, so older states load).
template <typename T>
auto readwrite_pickle(const char* what) {
  return py::pickle(
      [](const py::object& self) { return py::object(property_state(self, py::type::of<T>(), true)); },
      typed_state(what, [what](const py::object& state_obj) {
        py::dict state = state_dict(state_obj, what);
        py::object type = py::type::of<T>();
        const std::vector<std::string> known = bound_properties(type, true);
        py::object out = type();
        for (auto item : state) {
          const std::string name = py::str(item.first);
          if (std::find(known.begin(), known.end(), name) == known.end()) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            throw InvalidArgument(std::string(what) + " pickle state: unknown field '" + name + "'; expected one of " +
                                  list);
          }
          out.attr(name.c_str()) = item.second;
        }
        return out.cast<T>();
      }));
}

/// Setters of a record bound read-only: name -> function storing a Python value in the field.
template <typename C>
using FieldSetters = std::map<std::string, std::function<void(C&, py::handle)>>;

/// One entry of a FieldSetters table for member m.
template <typename C, typename D>
std::pair<const std::string, std::function<void(C&, py::handle)>> field_setter(const char* name, D C::*m) {
  return {name, [m](C& obj, py::handle v) { obj.*m = v.cast<D>(); }};
}

/// py::pickle for a record whose fields are bound read-only: the state is {name: value} over
/// every bound property (generic); unpickling sets each through `setters`, and a bound field
/// without a setter raises InvalidArgumentError (so a new field cannot be dropped silently).
template <typename C>
auto readonly_pickle(const char* what, const FieldSetters<C>& setters) {
  return py::pickle([](const py::object& self) { return py::object(property_state(self, py::type::of<C>(), false)); },
                    typed_state(what, [what, setters](const py::object& state_obj) {
                      py::dict state = state_dict(state_obj, what);
                      C out;
                      for (auto item : state) {
                        const std::string name = py::str(item.first);
                        auto it = setters.find(name);
                        if (it == setters.end()) {
                          throw InvalidArgument(std::string(what) + " pickle state: field '" + name +
                                                "' has no setter (expected one of the fields in its table)");
                        }
                        it->second(out, item.second);
                      }
                      return out;
                    }));
}

}  // namespace directik::bindings
