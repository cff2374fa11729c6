#pragma once
// The pybind11 casters of the collision types, shared by every binding file that takes or returns
// them (one definition: a caster specialisation must be the same in every translation unit).

#include <pybind11/pybind11.h>

#include <string>

#include "directik/collision.hpp"

// `Sphere.__new__(Sphere)` (or a pickle without a state) makes a Python object whose C++ value no
// constructor ran: reading it would read garbage. The casters of the types bound here refuse
// such objects with a TypeError; pybind11 registers exactly the instances it constructed.
namespace pybind11::detail {
template <typename T>
struct constructed_caster : type_caster_base<T> {
  bool load(handle src, bool convert) {
    const type_info* info = get_type_info(typeid(T));
    if (info != nullptr && PyObject_TypeCheck(src.ptr(), info->type)) {
      const value_and_holder v_h = reinterpret_cast<instance*>(src.ptr())->get_value_and_holder(info, false);
      if (v_h.inst != nullptr && !v_h.instance_registered()) {
        const std::string name = Py_TYPE(src.ptr())->tp_name;
        throw type_error(name + " object is not initialised (made by " + name +
                         ".__new__ without __init__, or unpickled without a state): expected an object made by its "
                         "constructor or by unpickling");
      }
    }
    return type_caster_base<T>::load(src, convert);
  }
};
template <>
class type_caster<directik::Sphere> : public constructed_caster<directik::Sphere> {};
template <>
class type_caster<directik::Capsule> : public constructed_caster<directik::Capsule> {};
template <>
class type_caster<directik::Cylinder> : public constructed_caster<directik::Cylinder> {};
template <>
class type_caster<directik::Box> : public constructed_caster<directik::Box> {};
template <>
class type_caster<directik::HalfSpace> : public constructed_caster<directik::HalfSpace> {};
template <>
class type_caster<directik::Scene> : public constructed_caster<directik::Scene> {};

/// A Shape argument by the exact class of the object: pybind11's generic variant caster tries
/// each alternative in turn and spends about 2 us on every miss (its cross-module lookup), which
/// would make a HalfSpace argument cost ten times a Sphere one.
template <>
struct type_caster<directik::Shape> {
  PYBIND11_TYPE_CASTER(directik::Shape, const_name("Sphere | Capsule | Cylinder | Box | HalfSpace"));
  bool load(handle src, bool) {
    return load_as<directik::Sphere>(src) || load_as<directik::Capsule>(src) || load_as<directik::Cylinder>(src) ||
           load_as<directik::Box>(src) || load_as<directik::HalfSpace>(src);
  }
  static handle cast(const directik::Shape& shape, return_value_policy, handle parent) {
    return std::visit([&](const auto& s) { return make_caster<decltype(s)>::cast(s, return_value_policy::copy, parent); },
                      shape);
  }

 private:
  template <typename T>
  bool load_as(handle src) {
    const type_info* info = get_type_info(typeid(T));
    if (info == nullptr || Py_TYPE(src.ptr()) != info->type) return false;
    make_caster<T> caster;
    if (!caster.load(src, false)) return false;
    value = cast_op<const T&>(caster);
    return true;
  }
};
}  // namespace pybind11::detail
