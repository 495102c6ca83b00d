// The bad-input matrix through the render session's post(): NaN
// and infinity in every float field of every scene edit kind (the cases of
// tests/scene/non_finite_edits.h, which applyEdit's test uses too) are each
// counted rejected and change nothing, the converged image equal to a
// from-scratch render of the scene as it was; and zero, negative and absurd
// render sizes, sample counts, tile sizes, light samples and depths are
// refused by the constructor and, posted, counted rejected with the reason on
// the next frame while the image keeps its size.
#include <catch2/catch.hpp>

#include <climits>
#include <functional>
#include <stdexcept>

#include "render/render_fixtures.h"
#include "render/render_session.h"
#include "render/session_test_support.h"
#include "scene/non_finite_edits.h"

namespace hgrid {
namespace {

using test::idle;
using test::smallOptions;

// One bad change of the render options each, with what the refusal says.
struct BadOptions {
  const char* what;
  std::function<void(RenderOptions&)> change;
};

const std::vector<BadOptions>& badOptions() {
  static const std::vector<BadOptions> cases{
      {"must be positive", [](RenderOptions& o) { o.width = 0; }},
      {"must be positive", [](RenderOptions& o) { o.height = 0; }},
      {"must be positive", [](RenderOptions& o) { o.width = -1; }},
      {"must be positive", [](RenderOptions& o) { o.height = INT_MIN; }},
      {"larger than 16384", [](RenderOptions& o) { o.width = kMaxRenderSide + 1; }},
      {"larger than 16384", [](RenderOptions& o) { o.height = INT_MAX; }},
      {"must be positive", [](RenderOptions& o) { o.spp = 0; }},
      {"must be positive", [](RenderOptions& o) { o.spp = -1; }},
      {"spp is more than", [](RenderOptions& o) { o.spp = kMaxSamplesPerPixel + 1; }},
      {"spp is more than", [](RenderOptions& o) { o.spp = INT_MAX; }},
      {"must be positive", [](RenderOptions& o) { o.tileSize = 0; }},
      {"must be positive", [](RenderOptions& o) { o.previewTileSize = 0; }},
      {"must be positive", [](RenderOptions& o) { o.trace.areaLightSamplesPerAxis = 0; }},
      {"must be positive", [](RenderOptions& o) { o.trace.maxDepth = -1; }},
      {"must be positive", [](RenderOptions& o) { o.previewMaxDepth = -1; }},
  };
  return cases;
}

}  // namespace

TEST_CASE("session bad input: NaN and infinity in every float of every edit kind are counted rejected",
          "[session][errors][matrix]") {
  const Scene start = test::mixedScene();
  RenderSession session(start, smallOptions());
  idle(session);
  const auto edits = test::nonFiniteEdits(start);
  REQUIRE(edits.size() > 150);
  for (const auto& [e, field] : edits) session.post(toEdit(e));
  const auto frame = idle(session);
  CHECK(frame->stats.editsPosted == edits.size());
  CHECK(frame->stats.editsRejected == edits.size());
  CHECK(frame->stats.editsApplied == 0);
  CHECK(frame->stats.editsCoalesced == 0);
  CHECK(frame->stats.editsDropped == 0);
  const Scene got = session.snapshot().get();
  INFO("first difference: " << test::firstDifference(got, start));
  CHECK(got == start);
  CHECK(frame->converged);
  CHECK(test::largestDifference(frame->image, test::reference(start, smallOptions())) == 0.0f);
}

TEST_CASE("session bad input: a bad move followed by a good one of the same object is still counted rejected",
          "[session][errors][matrix]") {
  Scene model = test::mixedScene();
  RenderSession session(model, smallOptions());
  idle(session);
  const SceneObjectId id = model.objects[2].id;
  const edit::Move good{id, {0.3f, 0.2f, 1.1f}};
  // Posted together: the worker takes them as one batch, where moves of one
  // object coalesce; the bad one must not vanish as "coalesced".
  session.post(edit::Move{id, {NAN, 0.0f, 0.0f}});
  session.post(edit::Scale{id, glm::vec3(INFINITY)});
  session.post(good);
  REQUIRE(applyEdit(model, good).applied());
  const auto frame = idle(session);
  CHECK(frame->stats.editsRejected == 2);
  CHECK(frame->stats.editsApplied + frame->stats.editsCoalesced == 1);
  const Scene got = session.snapshot().get();
  INFO("first difference: " << test::firstDifference(got, model));
  CHECK(got == model);
  CHECK(test::largestDifference(frame->image, test::reference(model, smallOptions())) == 0.0f);
}

TEST_CASE("session bad input: zero and absurd render sizes and sample counts are refused", "[session][errors][matrix]") {
  const Scene scene = test::mixedScene();
  for (const BadOptions& bad : badOptions()) {
    RenderOptions o = smallOptions();
    bad.change(o);
    INFO(bad.what);
    CHECK_THROWS_AS(RenderSession(scene, o), std::invalid_argument);
    CHECK_THROWS_WITH(RenderSession(scene, o), Catch::StartsWith("render options: ") && Catch::Contains(bad.what));
  }

  RenderSession session(scene, smallOptions());
  idle(session);
  std::uint64_t rejected = 0;
  for (const BadOptions& bad : badOptions()) {
    RenderOptions o = smallOptions();
    bad.change(o);
    INFO(bad.what);
    session.post(edit::SetRenderOptions{o});
    const auto frame = idle(session);
    CHECK(frame->stats.editsRejected == ++rejected);
    CHECK_THAT(frame->error, Catch::Contains("render options: ") && Catch::Contains(bad.what));
    CHECK(frame->image.width == smallOptions().width);
    CHECK(frame->image.height == smallOptions().height);
    CHECK_FALSE(frame->failed);
  }
  // The smallest image there is renders, and the worker still converges.
  RenderOptions tiny = smallOptions();
  tiny.width = tiny.height = tiny.spp = 1;
  session.post(edit::SetRenderOptions{tiny});
  const auto frame = idle(session);
  CHECK(frame->converged);
  CHECK(frame->image.width == 1);
  CHECK(test::largestDifference(frame->image, test::reference(scene, tiny)) == 0.0f);
}

}  // namespace hgrid
