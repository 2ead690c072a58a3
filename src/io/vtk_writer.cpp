#include "io/vtk_writer.h"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <map>
#include <ostream>

#include "util/output.h"

namespace millsim {
namespace {

/// One DataArray of `components` values to a tuple: Float64 (the field arrays: time and angle exactly),
/// Float32 (positions, velocities, radii: 7 significant digits, what ParaView draws; the .msf frame beside
/// holds the doubles) or Int32.
struct Array {
  enum Type { F64, F32, I32 };
  std::string name;
  Type type = F32;
  int components = 1;
  std::vector<double> f64;
  std::vector<float> f32;
  std::vector<std::int32_t> i32;

  static Array of(std::string name, Type type, int components = 1) { return Array{std::move(name), type, components, {}, {}, {}}; }
  const char* type_name() const { return type == F64 ? "Float64" : type == F32 ? "Float32" : "Int32"; }
  std::size_t values() const { return type == F64 ? f64.size() : type == F32 ? f32.size() : i32.size(); }
  std::uint64_t bytes() const { return values() * (type == F64 ? sizeof(double) : 4); }
  const char* data() const {
    return type == F64   ? reinterpret_cast<const char*>(f64.data())
           : type == F32 ? reinterpret_cast<const char*>(f32.data())
                         : reinterpret_cast<const char*>(i32.data());
  }
  void put(const Eigen::Vector3d& v) { f32.insert(f32.end(), {float(v.x()), float(v.y()), float(v.z())}); }
};

/// A PolyData file: points, one kind of cell (Verts or Polys), point, cell and field arrays.
struct PolyData {
  std::string comment;  // an XML comment before the root element
  std::vector<Array> field, point, cell;
  std::string point_attributes, cell_attributes;  // e.g. Scalars="species"
  Array points = Array::of("position_m", Array::F32, 3);
  std::string cell_kind;  // "Verts" or "Polys"
  Array connectivity = Array::of("connectivity", Array::I32), offsets = Array::of("offsets", Array::I32);
};

/// Appends a number in the shortest text that reads back as the same value of its type.
template <class T>
void put_number(std::string& s, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

/// Writes the document: arrays inline as text, or as offsets into the appended raw block that follows.
void write_polydata(const std::string& path, const PolyData& d, VtkEncoding enc) {
  const bool binary = enc == VtkEncoding::Binary;
  std::vector<const Array*> appended;  // in offset order
  std::uint64_t offset = 0;
  std::string x;
  x.reserve(binary ? 4096 : 64 + 24 * (d.points.values() * 4));
  auto array = [&](const Array& a, const std::string& indent, bool field) {
    x += indent + "<DataArray type=\"" + a.type_name() + "\" Name=\"" + a.name + "\"";
    if (a.components != 1) x += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
    if (field) x += " NumberOfTuples=\"" + std::to_string(a.values() / a.components) + "\"";
    if (binary) {
      x += " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
      offset += sizeof(std::uint64_t) + a.bytes();
      appended.push_back(&a);
      return;
    }
    x += " format=\"ascii\">\n" + indent + "  ";
    for (std::size_t k = 0; k < a.values(); ++k) {
      if (k) x += (k % (a.components == 1 ? 6 : a.components) == 0) ? "\n" + indent + "  " : " ";
      if (a.type == Array::F64)
        put_number(x, a.f64[k]);
      else if (a.type == Array::F32)
        put_number(x, a.f32[k]);
      else
        put_number(x, a.i32[k]);
    }
    x += "\n" + indent + "</DataArray>\n";
  };
  auto arrays = [&](const char* tag, const std::vector<const Array*>& list, const std::string& attributes, const std::string& indent, bool field) {
    x += indent + "<" + tag + (attributes.empty() ? "" : " " + attributes) + ">\n";
    for (const Array* a : list) array(*a, indent + "  ", field);
    x += indent + "</" + tag + ">\n";
  };
  auto all = [](const std::vector<Array>& v) {
    std::vector<const Array*> p;
    for (const auto& a : v) p.push_back(&a);
    return p;
  };
  const std::size_t n_points = d.points.values() / 3, n_cells = d.offsets.values();
  const char* order = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
  x += "<?xml version=\"1.0\"?>\n<!-- " + xml_escape(d.comment) + " -->\n";
  x += std::string("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"") + order + "\" header_type=\"UInt64\">\n  <PolyData>\n";
  arrays("FieldData", all(d.field), "", "    ", true);
  x += "    <Piece NumberOfPoints=\"" + std::to_string(n_points) + "\"";
  for (const char* kind : {"Verts", "Lines", "Strips", "Polys"})
    x += std::string(" NumberOf") + kind + "=\"" + (d.cell_kind == kind ? std::to_string(n_cells) : "0") + "\"";
  x += ">\n";
  arrays("PointData", all(d.point), d.point_attributes, "      ", false);
  arrays("CellData", all(d.cell), d.cell_attributes, "      ", false);
  arrays("Points", {&d.points}, "", "      ", false);
  if (!d.cell_kind.empty()) arrays(d.cell_kind.c_str(), {&d.connectivity, &d.offsets}, "", "      ", false);
  x += "    </Piece>\n  </PolyData>\n";
  AtomicFile file(path);
  std::ostream& o = file.stream();
  if (binary) {
    // Each block: its size in bytes (UInt64, header_type), then the values.
    x += "  <AppendedData encoding=\"raw\">\n   _";
    o.write(x.data(), std::streamsize(x.size()));
    for (const Array* a : appended) {
      const std::uint64_t n = a->bytes();
      o.write(reinterpret_cast<const char*>(&n), sizeof n);
      o.write(a->data(), std::streamsize(n));
    }
    o << "\n  </AppendedData>\n</VTKFile>\n";
  } else {
    x += "</VTKFile>\n";
    o.write(x.data(), std::streamsize(x.size()));
  }
  file.commit();
}

std::string number_text(double v) {
  std::string s;
  put_number(s, v);
  return s;
}

std::vector<Array> time_fields(double time_s, double drum_angle_rad) {
  Array t = Array::of("TimeValue", Array::F64), a = Array::of("drum_angle_rad", Array::F64);
  t.f64 = {time_s};
  a.f64 = {drum_angle_rad};
  return {t, a};
}

}  // namespace

void write_particles_vtp(const std::string& path, const Frame& f, VtkEncoding enc) {
  const std::size_t n = f.size();
  const ParticleProps& P = *f.props;
  PolyData d;
  d.comment = "millsim particles: t = " + number_text(f.time_s) + " s, drum angle " + number_text(f.drum_angle_rad) +
              " rad (from t = 0, in the direction of rotation), step " + std::to_string(f.step) +
              "; id = the particle's index (as in the .msf frame and particles.csv); species: 0 = ball, 1 = coal; contacts: touching "
              "neighbours and walls; SI units as the names say";
  d.field = time_fields(f.time_s, f.drum_angle_rad);
  Array id = Array::of("id", Array::I32), species = Array::of("species", Array::I32), radius = Array::of("radius_m", Array::F32),
        speed = Array::of("speed_m_s", Array::F32), velocity = Array::of("velocity_m_s", Array::F32, 3),
        omega = Array::of("omega_rad_s", Array::F32, 3);
  id.i32.resize(n);
  species.i32.resize(n);
  speed.f32.resize(n);
  radius.f32.resize(n);
  d.points.f32.reserve(3 * n);
  velocity.f32.reserve(3 * n);
  omega.f32.reserve(3 * n);
  d.connectivity.i32.resize(n);
  d.offsets.i32.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    id.i32[i] = std::int32_t(i);
    species.i32[i] = static_cast<std::int32_t>(P.species[i]);
    radius.f32[i] = float(P.radius_m[i]);
    speed.f32[i] = float(f.velocity_m_s[i].norm());
    d.points.put(f.position_m[i]);
    velocity.put(f.velocity_m_s[i]);
    omega.put(f.omega_rad_s[i]);
    d.connectivity.i32[i] = std::int32_t(i);
    d.offsets.i32[i] = std::int32_t(i + 1);
  }
  d.point = {std::move(id), std::move(species), std::move(radius), std::move(speed), std::move(velocity), std::move(omega)};
  // The contact count where the engine counted, and the particle fields where the scene asked (outputs.particle_forces).
  if (f.contacts.size() == n && n > 0) {
    Array a = Array::of("contacts", Array::I32);
    a.i32.assign(f.contacts.begin(), f.contacts.end());
    d.point.push_back(std::move(a));
  }
  for (const ParticleField& field : kParticleFields) {
    const std::vector<double>& values = f.*field.values;
    if (values.size() != n || n == 0) continue;
    Array a = Array::of(field.name, Array::F32);
    a.f32.assign(values.begin(), values.end());
    d.point.push_back(std::move(a));
  }
  d.point_attributes = "Scalars=\"species\" Vectors=\"velocity_m_s\"";
  d.cell_kind = "Verts";
  write_polydata(path, d, enc);
}

void write_drum_vtp(const std::string& path, const DrumMesh& mesh_at_zero, double time_s, double drum_angle_rad, VtkEncoding enc) {
  const DrumMesh m = posed(mesh_at_zero, drum_angle_rad);
  PolyData d;
  d.comment = "millsim drum: t = " + number_text(time_s) + " s, drum angle " + number_text(drum_angle_rad) +
              " rad (from t = 0, in the direction of rotation); triangles wound with normals into the drum; wall: 0 = shell stave, 1 = lifter, "
              "2 = end wall; m";
  d.field = time_fields(time_s, drum_angle_rad);
  Array wall = Array::of("wall", Array::I32);
  // Triangles that share a vertex (the two of a face, an end wall's fan) share its point: the mesh builder
  // computes a shared corner once, so equal vertices are equal to the bit.
  std::map<std::array<double, 3>, std::int32_t> index;
  for (const auto& [tris, code] :
       {std::pair{&m.shell, DrumWallCode::Stave}, {&m.lifters, DrumWallCode::Lifter}, {&m.end_walls, DrumWallCode::EndWall}})
    for (const Triangle& t : *tris) {
      for (const Eigen::Vector3d* v : {&t.a, &t.b, &t.c}) {
        const auto [it, added] = index.try_emplace({v->x(), v->y(), v->z()}, std::int32_t(index.size()));
        if (added) d.points.put(*v);
        d.connectivity.i32.push_back(it->second);
      }
      d.offsets.i32.push_back(std::int32_t(d.connectivity.values()));
      wall.i32.push_back(static_cast<std::int32_t>(code));
    }
  d.cell = {std::move(wall)};
  d.cell_attributes = "Scalars=\"wall\"";
  d.cell_kind = "Polys";
  write_polydata(path, d, enc);
}

void write_pvd(const std::string& path, const std::vector<PvdDataSet>& sets) {
  std::string x =
      "<?xml version=\"1.0\"?>\n<!-- millsim frames: timestep = simulated time, s (t = 0 when the drum starts to turn); part 0 = particles, "
      "part 1 = drum -->\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& s : sets)
    x += "    <DataSet timestep=\"" + number_text(s.time_s) + "\" group=\"\" part=\"" + std::to_string(s.part) + "\" file=\"" + xml_escape(s.file) +
         "\"/>\n";
  x += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path, x);
}

}  // namespace millsim
