// The enumerated scene keys: each key's values as an enum class, with its allowed names written once, here,
// in enum order (EnumNames<E>::names[i] is the name of the enumerator of value i). The schema takes a choice's
// allowed list and default name from them (scene_schema.cpp), the loader's values become enums by them, and
// everything that prints a value (manifests, engine settings strings, bench JSON, LIGGGHTS cases) prints
// enum_name(value).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <type_traits>

namespace millsim {

/// engine.kind
enum class EngineKind : std::uint8_t { Bullet = 0, Dem = 1 };
/// run.on_health
enum class HealthAction : std::uint8_t { Stop = 0, Warn = 1 };
/// engine.bullet.broadphase: sweep and prune, dynamic AABB tree, millsim's uniform grid
enum class Broadphase : std::uint8_t { Sap, Dbvt, Grid };
/// engine.bullet.drum_velocity: omega set each step, or Bullet's own from the change of pose
enum class DrumVelocity : std::uint8_t { Exact, Derived };
/// engine.dem.contact_law
enum class DemContactLaw : std::uint8_t { Linear, HertzMindlin };
/// engine.dem.stiffness: the linear law's normal stiffness rule
enum class DemStiffness : std::uint8_t { Modulus, ContactTime, Constant };
/// engine.dem.thread_policy
enum class ThreadPolicy : std::uint8_t { Adaptive, Fixed };
/// engine.dem.kernel
enum class DemKernel : std::uint8_t { Auto, Scalar };
/// outputs.vtk_encoding: appended raw arrays or text
enum class VtkEncoding : std::uint8_t { Binary, Ascii };
/// outputs.snapshots.color
enum class SnapshotColor : std::uint8_t { Species, Speed };
/// outputs.tracker_contacts: which contacts hold a riding ball (it has not detached) and which end a flight
enum class TrackerContacts : std::uint8_t { CoalHolds, All, BallsWalls };
/// charge.coal.placement: coal stacked on the balls (the paper's Eq. (1) bed) or mixed among them (in the ball voids)
enum class CoalPlacement : std::uint8_t { Stacked, Premixed };
/// outputs.vibration.load: where along the mill the slice's shell load acts (observe/shell_load.h)
enum class VibrationLoad : std::uint8_t { Slice, Uniform };
/// mill.liner.kind: lifter bars on faceted staves, a wave liner, or a triangle mesh from an STL file
enum class LinerKind : std::uint8_t { Bars, Wave, Stl };

/// The names of an enum's values, in enum order (specialised below for each enumerated key).
template <class E>
struct EnumNames;

// EnumNames<E> for one enum: MILLSIM_ENUM_NAMES(Broadphase, "sap", "dbvt", "grid") (the names in enum order).
#define MILLSIM_ENUM_NAMES(E, ...)                                                            \
  template <>                                                                                 \
  struct EnumNames<E> {                                                                       \
    static constexpr auto names = std::to_array<std::string_view>({__VA_ARGS__});              \
  }

MILLSIM_ENUM_NAMES(EngineKind, "bullet", "dem");
MILLSIM_ENUM_NAMES(HealthAction, "stop", "warn");
MILLSIM_ENUM_NAMES(Broadphase, "sap", "dbvt", "grid");
MILLSIM_ENUM_NAMES(DrumVelocity, "exact", "derived");
MILLSIM_ENUM_NAMES(DemContactLaw, "linear", "hertz_mindlin");
MILLSIM_ENUM_NAMES(DemStiffness, "modulus", "contact_time", "constant");
MILLSIM_ENUM_NAMES(ThreadPolicy, "adaptive", "fixed");
MILLSIM_ENUM_NAMES(DemKernel, "auto", "scalar");
MILLSIM_ENUM_NAMES(VtkEncoding, "binary", "ascii");
MILLSIM_ENUM_NAMES(SnapshotColor, "species", "speed");
MILLSIM_ENUM_NAMES(TrackerContacts, "coal_holds", "all", "balls_walls");
MILLSIM_ENUM_NAMES(CoalPlacement, "stacked", "premixed");
MILLSIM_ENUM_NAMES(VibrationLoad, "slice", "uniform");
MILLSIM_ENUM_NAMES(LinerKind, "bars", "wave", "stl");
#undef MILLSIM_ENUM_NAMES

/// An enum whose value names are in EnumNames<E>.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::names; };

/// The name of a value ("sap"); "?" for a value outside the enum. The view is of a string literal (NUL-terminated).
template <NamedEnum E>
constexpr std::string_view enum_name(E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < EnumNames<E>::names.size() ? EnumNames<E>::names[i] : std::string_view("?");
}

/// The value of a name; nullopt if it is none of EnumNames<E>::names.
template <NamedEnum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i)
    if (EnumNames<E>::names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace millsim
