#include "report/scene_keys_text.h"

#include <sstream>

#include "scene/scene_schema.h"

namespace millsim {

std::string scene_keys_text() {
  std::ostringstream out;
  for (const SceneKey& k : scene_keys()) {
    std::string def = k.required ? "required" : k.get ? format_value(k.def) + (k.unit_suffix()) : k.def_note;
    if (k.get && !k.def_note.empty()) def += " (" + k.def_note + ")";
    out << k.dotted() << " = " << def << "\n    " << key_type_name(k.type) << "; allowed: " << k.allowed()
        << (k.limits.empty() ? "" : "; " + k.limits) << "\n    " << k.meaning << "\n";
  }
  return out.str();
}

}  // namespace millsim
