#pragma once
// Refusal of bound objects that no constructor initialised. `Cls.__new__(Cls)` and a pickle
// without a state (copyreg.__newobj__ and no BUILD) give a Python object whose C++ value was
// never constructed: pybind11 allocates raw memory for it on first use, so reading a field
// would read garbage and an Eigen member would be freed or indexed at a garbage address. Every
// bound class gets a type caster that raises TypeError instead; bindings.hpp includes this
// header, so every binding file sees the casters before it uses the types.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <typeinfo>

#include "directik/dh.hpp"
#include "directik/model_file.hpp"
#include "directik/robot.hpp"
#include "directik/search.hpp"
#include "directik/task.hpp"

namespace directik::bindings {

/// Throws TypeError when src is an instance of the bound C++ type `type` whose value no
/// constructor (__init__, a factory, unpickling with a state) registered. pybind11 registers
/// every instance it constructs or wraps (also references into other objects, such as
/// Solver.options), and only those.
inline void require_initialised(pybind11::handle src, const std::type_info& type) {
  namespace pyd = pybind11::detail;
  const pyd::type_info* info = pyd::get_type_info(type);
  if (info == nullptr || !PyObject_TypeCheck(src.ptr(), info->type)) return;
  auto* inst = reinterpret_cast<pyd::instance*>(src.ptr());
  const pyd::value_and_holder v_h = inst->get_value_and_holder(info, false);
  if (v_h.inst == nullptr || v_h.instance_registered()) return;
  const std::string name = Py_TYPE(src.ptr())->tp_name;
  throw pybind11::type_error(name + " object is not initialised (made by " + name +
                             ".__new__ without __init__, or unpickled without a state): expected an object made by " +
                             "its constructor, a loader or unpickling");
}

}  // namespace directik::bindings

namespace pybind11::detail {

/// The caster of a bound class T, refusing uninitialised instances.
template <typename T>
struct initialised_caster : type_caster_base<T> {
  bool load(handle src, bool convert) {
    directik::bindings::require_initialised(src, typeid(T));
    return type_caster_base<T>::load(src, convert);
  }
};

#define DIRECTIK_INITIALISED_CASTER(T) \
  template <>                          \
  class type_caster<T> : public initialised_caster<T> {}

DIRECTIK_INITIALISED_CASTER(directik::Link);
DIRECTIK_INITIALISED_CASTER(directik::Inertia);
DIRECTIK_INITIALISED_CASTER(directik::DHRow);
DIRECTIK_INITIALISED_CASTER(directik::Robot);
DIRECTIK_INITIALISED_CASTER(directik::ModelFile);
DIRECTIK_INITIALISED_CASTER(directik::Task);
DIRECTIK_INITIALISED_CASTER(directik::SolverOptions);
DIRECTIK_INITIALISED_CASTER(directik::SolveResult);
DIRECTIK_INITIALISED_CASTER(directik::Solver);
#undef DIRECTIK_INITIALISED_CASTER

/// std::shared_ptr<Robot> arguments (the holder caster) too: pybind11's own check there raises
/// a RuntimeError that does not say why.
template <>
class type_caster<std::shared_ptr<directik::Robot>>
    : public copyable_holder_caster<directik::Robot, std::shared_ptr<directik::Robot>> {
 public:
  bool load(handle src, bool convert) {
    directik::bindings::require_initialised(src, typeid(directik::Robot));
    return copyable_holder_caster<directik::Robot, std::shared_ptr<directik::Robot>>::load(src, convert);
  }
};

}  // namespace pybind11::detail
