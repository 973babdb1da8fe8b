#include "scene/write.h"

#include <charconv>
#include <cstdio>
#include <sstream>

namespace lightlab::scene {
namespace {

std::string number(float v) { return writeFloat(v); }

template <int N>
std::string array(const glm::vec<N, float>& v) {
  return writeVector(v);
}

std::string quoted(const std::string& text) {
  std::string s = "\"";
  for (unsigned char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += char(c);
    } else if (c < 0x20 || c == 0x7f) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04X", unsigned(c));
      s += u;
    } else {
      s += char(c);
    }
  }
  return s + "\"";
}

const char* specularModelName(SpecularModel m) {
  switch (m) {
    case SpecularModel::Phong:
      return "\"phong\"";
    case SpecularModel::TorranceSparrow:
      return "\"torrance-sparrow\"";
    case SpecularModel::Blinn:
      break;
  }
  return "\"blinn\"";
}

const char* attenuationModelName(AttenuationModel m) {
  switch (m) {
    case AttenuationModel::InverseSquare:
      return "\"inverse-square\"";
    case AttenuationModel::Clamped:
      return "\"clamped\"";
    case AttenuationModel::Observer:
      return "\"observer\"";
    case AttenuationModel::GL:
      break;
  }
  return "\"gl\"";
}

void material(std::ostringstream& out, const char* table, const Material& m) {
  out << "[" << table << "]\n";
  out << "ambient = " << array(m.ambient) << "\n";
  out << "diffuse = " << array(m.diffuse) << "\n";
  out << "specular = " << array(m.specular) << "\n";
  out << "emission = " << array(m.emission) << "\n";
  out << "shininess = " << number(m.shininess) << "\n";
}

}  // namespace

// std::to_chars gives the shortest decimal that reads back as `v` ("nan" or "-nan", "inf" or
// "-inf" for the others, as TOML spells them).
std::string writeFloat(float v) {
  char text[32];
  auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  (void)ec;  // 32 characters always hold a float
  std::string s(text, end);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string writeScene(const Scene& s, const std::string& header) {
  std::ostringstream out;
  if (!header.empty()) {
    std::istringstream lines(header);
    for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
    out << "\n";
  }
  out << "[scene]\n";
  out << "title = " << quoted(s.info.title) << "\n";
  out << "notice = " << quoted(s.info.notice) << "\n";
  out << "lecture = " << quoted(s.info.lecture) << "\n\n";

  out << "[image]\n";
  out << "width = " << s.image.width << "\nheight = " << s.image.height << "\n";
  out << "background = " << array(s.image.background) << "\n\n";

  const Camera& c = s.camera;
  out << "[camera]\n";
  out << "projection = " << (c.projection == Projection::Ortho ? "\"ortho\"" : "\"perspective\"")
      << "\n";
  out << "eye = " << array(c.eye) << "\ncenter = " << array(c.center) << "\nup = " << array(c.up)
      << "\n";
  out << "fov_y = " << number(c.fovY) << "\northo = " << array(c.ortho) << "\n";
  out << "near = " << number(c.zNear) << "\nfar = " << number(c.zFar) << "\n\n";

  out << "[model]\n";
  out << "ambient = " << array(s.model.ambient) << "\n";
  out << "local_viewer = " << (s.model.localViewer ? "true" : "false") << "\n";
  out << "two_side = " << (s.model.twoSide ? "true" : "false") << "\n";
  out << "color_control = "
      << (s.model.colorControl == ColorControl::SeparateSpecular ? "\"separate_specular\""
                                                                 : "\"single\"")
      << "\n\n";

  out << "[render]\n";
  const Shade sh = s.render.shade;
  out << "shade = "
      << (sh == Shade::Flat    ? "\"flat\""
          : sh == Shade::Phong ? "\"phong\""
                               : "\"smooth\"")
      << "\n";
  const NormalMode nm = s.render.normalize;
  out << "normalize = "
      << (nm == NormalMode::Rescale     ? "\"rescale\""
          : nm == NormalMode::Normalize ? "\"normalize\""
                                        : "\"none\"")
      << "\n";
  out << "target = " << (s.render.target == Target::Reference ? "\"reference\"" : "\"gl\"") << "\n";
  // The lecture's models (docs/models.md): written only when not GL's, as the loader accepts
  // them only with target = "reference" (Warn's spot aside).
  if (s.render.specularModel != SpecularModel::Blinn)
    out << "specular_model = " << specularModelName(s.render.specularModel) << "\n";
  if (s.render.attenuationModel != AttenuationModel::GL)
    out << "attenuation_model = " << attenuationModelName(s.render.attenuationModel) << "\n";

  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    out << "\n[[lights]]   # GL_LIGHT" << i << "\n";
    out << "position = " << array(l.position) << "\n";
    out << "space = " << (l.space == LightSpace::World ? "\"world\"" : "\"eye\"") << "\n";
    out << "ambient = " << array(l.ambient) << "\n";
    out << "diffuse = " << array(l.diffuse) << "\n";
    out << "specular = " << array(l.specular) << "\n";
    out << "spot_direction = " << array(l.spotDirection) << "\n";
    out << "spot_exponent = " << number(l.spotExponent) << "\n";
    out << "spot_cutoff = " << number(l.spotCutoff) << "\n";
    if (l.spotModel != SpotModel::GL) out << "spot_model = \"warn\"\n";
    // Written whenever the light sets one: a directional light may say "gl" (the loader
    // refuses any other model there), and the value read back is then set too.
    if (l.attenuationModel)
      out << "attenuation_model = " << attenuationModelName(*l.attenuationModel) << "\n";
    // 1/d² and 1/(d0 + d) take no coefficients: the loader refuses them there.
    const AttenuationModel used = s.attenuationModelOf(i);
    if (used == AttenuationModel::GL || used == AttenuationModel::Clamped)
      out << "attenuation = " << array(l.attenuation) << "\n";
  }

  for (const Object& o : s.objects) {
    const MeshSpec& m = o.mesh;
    out << "\n[[objects]]\n";
    out << "mesh = \"" << meshKindName(m.kind) << "\"\n";
    switch (m.kind) {
      case MeshKind::Sphere:
        out << "slices = " << m.slices << "\nstacks = " << m.stacks << "\n";
        break;
      case MeshKind::Cylinder:
        out << "slices = " << m.slices << "\nstacks = " << m.stacks << "\n";
        out << "capped = " << (m.capped ? "true" : "false") << "\n";
        break;
      case MeshKind::Torus:
        out << "sides = " << m.sides << "\nrings = " << m.rings << "\n";
        out << "inner_radius = " << number(m.innerRadius)
            << "\nouter_radius = " << number(m.outerRadius) << "\n";
        break;
      case MeshKind::Plane:
      case MeshKind::Cube:
        out << "divisions = " << m.divisions << "\n";
        break;
    }
    out << "translate = " << array(o.translate) << "\n";
    if (o.rotate) {
      out << "rotate = [" << number(o.rotate->angle) << ", " << number(o.rotate->axis.x) << ", "
          << number(o.rotate->axis.y) << ", " << number(o.rotate->axis.z) << "]\n";
    }
    out << "scale = " << array(o.scale) << "\n";
    if (o.lights) {
      out << "lights = [";
      for (std::size_t k = 0; k < o.lights->size(); ++k) out << (k ? ", " : "") << (*o.lights)[k];
      out << "]\n";
    }
    if (o.specularModel) out << "specular_model = " << specularModelName(*o.specularModel) << "\n";
    // Torrance–Sparrow's parameters; kept (unused) by the other models, as the loader does.
    const Object defaults;
    if (o.roughness != defaults.roughness) out << "roughness = " << number(o.roughness) << "\n";
    if (o.refractiveIndex != defaults.refractiveIndex)
      out << "refractive_index = " << number(o.refractiveIndex) << "\n";
    material(out, "objects.material", o.front);
    if (o.back) material(out, "objects.back_material", *o.back);
  }
  return out.str();
}

}  // namespace lightlab::scene
