#include "scene/presets.h"

#include <array>

namespace lightlab::scene {
namespace {

Material make(glm::vec3 ambient, glm::vec3 diffuse, glm::vec3 specular, float shininess) {
  Material m;
  m.ambient = glm::vec4(ambient, 1.0f);
  m.diffuse = glm::vec4(diffuse, 1.0f);
  m.specular = glm::vec4(specular, 1.0f);
  m.emission = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.shininess = shininess;
  return m;
}

// teapots.c (SGI, 1994) via F. Devernay's table and the SIGGRAPH '99 course notes (§10.8,
// Table 7, which adds pewter); shininess is the table's factor × 128, as
// app/scenes/material-presets.toml writes it. Alphas are 1 (no blending here).
const std::array<MaterialPreset, 18> kPresets{{
    {"brass", make({0.329412f, 0.223529f, 0.027451f}, {0.780392f, 0.568627f, 0.113725f},
                   {0.992157f, 0.941176f, 0.807843f}, 27.897436f)},
    {"bronze", make({0.2125f, 0.1275f, 0.054f}, {0.714f, 0.4284f, 0.18144f},
                    {0.393548f, 0.271906f, 0.166721f}, 25.6f)},
    {"chrome",
     make({0.25f, 0.25f, 0.25f}, {0.4f, 0.4f, 0.4f}, {0.774597f, 0.774597f, 0.774597f}, 76.8f)},
    {"copper", make({0.19125f, 0.0735f, 0.0225f}, {0.7038f, 0.27048f, 0.0828f},
                    {0.256777f, 0.137622f, 0.086014f}, 12.8f)},
    {"gold", make({0.24725f, 0.1995f, 0.0745f}, {0.75164f, 0.60648f, 0.22648f},
                  {0.628281f, 0.555802f, 0.366065f}, 51.2f)},
    {"pewter", make({0.105882f, 0.058824f, 0.113725f}, {0.427451f, 0.470588f, 0.541176f},
                    {0.333333f, 0.333333f, 0.521569f}, 9.84615f)},
    {"silver", make({0.19225f, 0.19225f, 0.19225f}, {0.50754f, 0.50754f, 0.50754f},
                    {0.508273f, 0.508273f, 0.508273f}, 51.2f)},
    {"emerald", make({0.0215f, 0.1745f, 0.0215f}, {0.07568f, 0.61424f, 0.07568f},
                     {0.633f, 0.727811f, 0.633f}, 76.8f)},
    {"jade", make({0.135f, 0.2225f, 0.1575f}, {0.54f, 0.89f, 0.63f},
                  {0.316228f, 0.316228f, 0.316228f}, 12.8f)},
    {"obsidian", make({0.05375f, 0.05f, 0.06625f}, {0.18275f, 0.17f, 0.22525f},
                      {0.332741f, 0.328634f, 0.346435f}, 38.4f)},
    {"pearl", make({0.25f, 0.20725f, 0.20725f}, {1.0f, 0.829f, 0.829f},
                   {0.296648f, 0.296648f, 0.296648f}, 11.264f)},
    {"ruby", make({0.1745f, 0.01175f, 0.01175f}, {0.61424f, 0.04136f, 0.04136f},
                  {0.727811f, 0.626959f, 0.626959f}, 76.8f)},
    {"turquoise", make({0.1f, 0.18725f, 0.1745f}, {0.396f, 0.74151f, 0.69102f},
                       {0.297254f, 0.30829f, 0.306678f}, 12.8f)},
    {"black plastic", make({0.0f, 0.0f, 0.0f}, {0.01f, 0.01f, 0.01f}, {0.5f, 0.5f, 0.5f}, 32.0f)},
    {"cyan plastic", make({0.0f, 0.1f, 0.06f}, {0.0f, 0.50980392f, 0.50980392f},
                          {0.50196078f, 0.50196078f, 0.50196078f}, 32.0f)},
    {"red plastic", make({0.0f, 0.0f, 0.0f}, {0.5f, 0.0f, 0.0f}, {0.7f, 0.6f, 0.6f}, 32.0f)},
    {"white rubber", make({0.05f, 0.05f, 0.05f}, {0.5f, 0.5f, 0.5f}, {0.7f, 0.7f, 0.7f}, 10.0f)},
    {"GL default", Material{}},
}};

}  // namespace

std::span<const MaterialPreset> materialPresets() { return kPresets; }

const MaterialPreset* findPreset(const Material& m) {
  for (const MaterialPreset& p : kPresets)
    if (p.material == m) return &p;
  return nullptr;
}

}  // namespace lightlab::scene
