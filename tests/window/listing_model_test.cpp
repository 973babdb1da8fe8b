// The listing's literals (app/window/listing_model.h): each numeric literal of a state call is
// bound to the scene value it came from; setting it through the editor changes that value and
// only it, is one undo step, and the next render's listing shows the new value. The camera's
// glLoadMatrixf calls carry the calls a person writes. Renders with OSMesa (no display).
#include "window/listing_model.h"
#include "gl/backend.h"
#include "gl/driver.h"
#include "scene/edit.h"
#include "scene/load.h"
#include "scene/prepared.h"
#include "window_test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace lightlab::window {
namespace {

gl::CallTrace trace(const scene::Scene& s) {
  const scene::PreparedScene prepared = scene::prepare(s);
  gl::BackendOptions options;
  options.width = prepared.width;
  options.height = prepared.height;
  gl::BackendResult created = gl::createBackend(options);
  EXPECT_TRUE(created.backend) << created.error;
  if (!created.backend) return {};
  gl::Driver driver(*created.backend);
  gl::DrawResult drawn = driver.draw(s, prepared);
  EXPECT_TRUE(drawn.ok()) << drawn.error;
  return std::move(drawn.trace);
}

const ListingLine* lineStarting(const std::vector<ListingLine>& lines, const std::string& start,
                                std::size_t nth = 0) {
  for (const ListingLine& l : lines)
    if (l.text.rfind(start, 0) == 0 && nth-- == 0) return &l;
  return nullptr;
}

TEST(ListingModel, LightDiffuseLiteralEditsTheLightAndUndoes) {
  scene::SceneEditor editor(gallery("coloured-lights"));
  const glm::vec4 before = editor.state().lights[0].diffuse;
  const std::vector<ListingLine> lines = listingModel(trace(editor.scene()), editor.scene());
  const ListingLine* diffuse = lineStarting(lines, "glLightfv(GL_LIGHT0, GL_DIFFUSE");
  ASSERT_NE(diffuse, nullptr);
  ASSERT_EQ(diffuse->literals.size(), 4u) << diffuse->text;
  for (int c = 0; c < 4; ++c) {
    const Literal& l = diffuse->literals[std::size_t(c)];
    EXPECT_EQ(l.component, c);
    EXPECT_EQ(l.value, before[c]);
  }
  // The literal's characters are the number's.
  const Literal& green = diffuse->literals[1];
  EXPECT_EQ(std::stof(diffuse->text.substr(green.begin, green.end - green.begin)), before.y);

  const std::size_t depth = editor.undoDepth();
  ASSERT_TRUE(applyLiteral(editor, green, 0.25f));
  ASSERT_TRUE(applyLiteral(editor, green, 0.375f));  // the same drag: one step
  EXPECT_EQ(editor.state().lights[0].diffuse, glm::vec4(before.x, 0.375f, before.z, before.w));
  EXPECT_EQ(editor.undoDepth(), depth + 1);
  const std::vector<ListingLine> edited = listingModel(trace(editor.scene()), editor.scene());
  const ListingLine* now = lineStarting(edited, "glLightfv(GL_LIGHT0, GL_DIFFUSE");
  ASSERT_NE(now, nullptr);
  EXPECT_EQ(now->literals[1].value, 0.375f) << now->text;
  EXPECT_NE(now->text.find(", 0.375, "), std::string::npos) << now->text;

  editor.endGesture();
  ASSERT_TRUE(editor.undo());
  EXPECT_EQ(editor.state().lights[0].diffuse, before);
}

TEST(ListingModel, MaterialLiteralEditsTheObjectsDrawnWithThatValueOnly) {
  scene::SceneEditor editor(gallery("material-presets"));
  const scene::Scene original = editor.scene();
  ASSERT_GE(original.objects.size(), 3u);
  const std::vector<ListingLine> lines = listingModel(trace(original), original);
  // The second object's diffuse call (the presets differ: each object issues its own).
  const ListingLine* second = nullptr;
  for (std::size_t n = 0; n < 8 && !second; ++n) {
    const ListingLine* l = lineStarting(lines, "glMaterialfv(", n);
    if (l && l->text.find("GL_DIFFUSE") != std::string::npos && !l->literals.empty() &&
        !l->literals[0].frontObjects.empty() && l->literals[0].frontObjects.front() == 1)
      second = l;
  }
  ASSERT_NE(second, nullptr);
  const Literal& red = second->literals[0];
  EXPECT_EQ(red.target, LiteralTarget::MaterialColor);
  EXPECT_EQ(red.value, original.objects[1].front.diffuse.x);
  ASSERT_TRUE(applyLiteral(editor, red, 0.125f));
  for (std::size_t k = 0; k < original.objects.size(); ++k) {
    const bool drawnWithIt = std::find(red.frontObjects.begin(), red.frontObjects.end(), int(k)) !=
                             red.frontObjects.end();
    const float want = drawnWithIt ? 0.125f : original.objects[k].front.diffuse.x;
    EXPECT_EQ(editor.scene().objects[k].front.diffuse.x, want) << "object " << k;
    EXPECT_EQ(editor.scene().objects[k].front.diffuse.y, original.objects[k].front.diffuse.y);
  }
  EXPECT_EQ(editor.scene().objects[0].front.diffuse, original.objects[0].front.diffuse);
  ASSERT_TRUE(editor.undo());
  EXPECT_EQ(editor.scene().objects[1].front.diffuse, original.objects[1].front.diffuse);
}

TEST(ListingModel, EveryStateCallLiteralIsBound) {
  scene::SceneEditor editor(gallery("spot"));
  const std::vector<ListingLine> lines = listingModel(trace(editor.scene()), editor.scene());
  std::size_t stateCalls = 0;
  for (const ListingLine& l : lines) {
    const bool state = l.text.rfind("glLightf", 0) == 0 || l.text.rfind("glMaterialf", 0) == 0 ||
                       l.text.rfind("glLightModelfv", 0) == 0 ||
                       l.text.rfind("glClearColor", 0) == 0;
    if (!state) continue;
    ++stateCalls;
    EXPECT_FALSE(l.literals.empty()) << l.text;
  }
  EXPECT_GT(stateCalls, 5u);
  // The spot's cutoff, dragged: the light's cutoff.
  const ListingLine* cutoff = lineStarting(lines, "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF");
  ASSERT_NE(cutoff, nullptr);
  ASSERT_TRUE(applyLiteral(editor, cutoff->literals.at(0), 20.0f));
  EXPECT_EQ(editor.state().lights[0].spotCutoff, 20.0f);
}

TEST(ListingModel, CameraMatricesShowTheCallsAPersonWrites) {
  const scene::Scene s = gallery("material-presets");
  const std::vector<ListingLine> lines = listingModel(trace(s), s);
  std::size_t projections = 0, views = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].text.rfind("glLoadMatrixf", 0) != 0) continue;
    const std::string& note = lines[i].note;
    if (note.rfind("= gluPerspective(", 0) == 0 || note.rfind("= glOrtho(", 0) == 0) {
      ++projections;
      if (s.camera.projection == scene::Projection::Perspective) {
        EXPECT_NE(note.find("glFrustum("), std::string::npos) << note;
      }
    } else {
      EXPECT_EQ(note.rfind("= gluLookAt(", 0), 0u) << lines[i].text << " / " << note;
      ++views;
    }
  }
  EXPECT_EQ(projections, 1u);
  EXPECT_GE(views, s.objects.size());  // one modelview an object at least
  // An object's translation appears beside its matrix.
  bool translated = false;
  for (const ListingLine& l : lines)
    translated = translated || l.note.find("glTranslatef(") != std::string::npos;
  EXPECT_TRUE(translated);
}

}  // namespace
}  // namespace lightlab::window
