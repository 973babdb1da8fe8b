#include "reference/models.h"

#include <memory>

namespace lightlab::reference {

bool usesModels(const scene::Scene& scene, std::size_t objectIndex) {
  if (objectIndex >= scene.objects.size()) return false;
  if (scene.specularModelOf(objectIndex) != scene::SpecularModel::Blinn) return true;
  for (int index : enabledLights(scene, objectIndex)) {
    const auto i = static_cast<std::size_t>(index);
    if (scene.attenuationModelOf(i) != scene::AttenuationModel::GL) return true;
    if (scene.lights[i].spotModel != scene::SpotModel::GL) return true;
  }
  return false;
}

bool usesModels(const scene::Scene& scene) {
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    if (usesModels(scene, o)) return true;
  return false;
}

template <class T>
ShaderFactory<T> sceneShaders(const scene::Scene& scene, const scene::PreparedScene& prepared) {
  // Built once per object (the light × material products, the CPU constants), shared by the
  // shaders the renderer asks for.
  std::vector<PointShader<T>> shaders;
  for (std::size_t o = 0; o < prepared.objects.size() && o < scene.objects.size(); ++o) {
    if (usesModels(scene, o)) {
      auto l = std::make_shared<const ModelLighting<T>>(makeModelSetup<T>(scene, prepared, o));
      shaders.push_back([l](const glm::vec<4, T>& p, const glm::vec<3, T>& n, bool back) {
        const LitColor<T> c = l->shade(p, n, back);
        return ShadedColor<T>{c.primary, c.secondary};
      });
    } else {
      auto l = std::make_shared<const Lighting<T>>(makeSetup<T>(scene, prepared, o));
      shaders.push_back([l](const glm::vec<4, T>& p, const glm::vec<3, T>& n, bool back) {
        const LitColor<T> c = l->shade(p, n, back);
        return ShadedColor<T>{c.primary, c.secondary};
      });
    }
  }
  return [shaders = std::move(shaders)](std::size_t o) { return shaders.at(o); };
}

template <class T>
RenderOutput<T> renderScene(const scene::Scene& scene, const scene::PreparedScene& prepared,
                            const RenderOptions& options) {
  if (!usesModels(scene)) return render<T>(scene, prepared, options);
  ShaderFactory<T> shaders;
  try {
    shaders = sceneShaders<T>(scene, prepared);
  } catch (const std::exception& e) {
    RenderOutput<T> out;
    out.error = std::string("the lighting refused the scene: ") + e.what();
    return out;
  }
  return renderWith<T>(scene, prepared, options, shaders);
}

template class ModelLighting<float>;
template class ModelLighting<double>;
template class ModelLighting<long double>;

#define LIGHTLAB_INSTANTIATE(T)                                                                \
  template ShaderFactory<T> sceneShaders<T>(const scene::Scene&, const scene::PreparedScene&); \
  template RenderOutput<T> renderScene<T>(const scene::Scene&, const scene::PreparedScene&,    \
                                          const RenderOptions&);
LIGHTLAB_INSTANTIATE(float)
LIGHTLAB_INSTANTIATE(double)
LIGHTLAB_INSTANTIATE(long double)
#undef LIGHTLAB_INSTANTIATE

}  // namespace lightlab::reference
