// The open project changed on disk: another program's save asks
// to reload, and Reload gives the new file's scene; with unsaved changes
// Keep Mine leaves the document as it was, modified; the studio's own saves
// never ask. And the Preferences: the dialog edits them, they are stored,
// and each takes effect (autosave interval, previews, threads, the
// structure of a new scene).
#include <catch2/catch.hpp>

#include <QAbstractButton>
#include <QMessageBox>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTimer>

#include "autosaver.h"
#include "document_commands.h"
#include "io/project_file.h"
#include "preferences_dialog.h"
#include "project_watcher.h"
#include "session_host.h"
#include "stats_dock.h"
#include "studio_settings.h"
#include "studio_test_support.h"

namespace hgrid::studio {
namespace {

using test::Studio;
using test::BoxAnswerer;
using test::waitFor;

Scene otherScene() {
  Scene scene = makeBuiltinScene("sphereflake:1");
  scene.objects.resize(4);
  return scene;
}

}  // namespace

TEST_CASE("changed on disk: another program's save asks to reload, our own saves never ask", "[studio][files]") {
  const QTemporaryDir folder;
  const QString project = QDir(folder.path()).filePath("watched.hgrid");
  saveProject(makeBuiltinScene("sphereflake:1"), project.toStdString());
  Studio s(loadProject(project.toStdString()), project);

  SECTION("unmodified: Reload gives the new file") {
    BoxAnswerer reload(QMessageBox::Yes);
    saveProject(otherScene(), project.toStdString());
    REQUIRE(waitFor([&] { return s.doc().scene().objects.size() == 4; }));
    CHECK(reload.asked == 1);
    CHECK(reload.lastText.contains("watched.hgrid"));
    CHECK(s.doc().scene() == loadProject(project.toStdString()));
    CHECK_FALSE(s.doc().isModified());

    // A second change is seen too (the rename replaced the watched file).
    Scene third = otherScene();
    third.objects.resize(2);
    saveProject(third, project.toStdString());
    REQUIRE(waitFor([&] { return s.doc().scene().objects.size() == 2; }));
    CHECK(reload.asked == 2);
  }

  SECTION("modified: Keep Mine keeps the document and its changes") {
    const SceneObject& o = s.doc().scene().objects.front();
    Transform moved = o.transform;
    moved.translation.x += 2.0f;
    pushTransforms(s.doc(), {{o.id, moved}}, newInteraction());
    const Scene mine = s.doc().scene();
    BoxAnswerer keep(QMessageBox::No);
    saveProject(otherScene(), project.toStdString());
    REQUIRE(waitFor([&] { return keep.asked == 1; }));
    CHECK(keep.lastText.contains("unsaved changes"));
    CHECK(s.doc().scene() == mine);
    CHECK(s.doc().isModified());
  }

  SECTION("our own save") {
    BoxAnswerer any(QMessageBox::No);
    const SceneObject& o = s.doc().scene().objects.front();
    Transform moved = o.transform;
    moved.translation.x += 2.0f;
    pushTransforms(s.doc(), {{o.id, moved}}, newInteraction());
    REQUIRE(s.window.action("save"));
    s.window.action("save")->trigger();
    CHECK_FALSE(s.doc().isModified());
    QTest::qWait(1000);  // well past the watcher's quiet time
    CHECK(any.asked == 0);
  }
}

TEST_CASE("preferences: the dialog edits them, they are kept, each takes effect", "[studio][preferences]") {
  Studio s(makeBuiltinScene("sphereflake:1"));
  const settings::Preferences before = s.window.preferences();
  CHECK(before == settings::preferences());

  settings::Preferences p;
  p.threads = 1;
  p.autosaveSeconds = 5;
  p.previews = false;
  p.defaultStructure = AccelKind::Bvh;
  REQUIRE_FALSE(p == before);
  {
    PreferencesDialog dialog(p);
    CHECK(dialog.preferences() == p);  // what it shows is what it gives back
    dialog.findChild<QSpinBox*>("autosaveSeconds")->setValue(0);
    CHECK(dialog.preferences().autosaveSeconds == 0);
  }

  s.window.setPreferences(p);
  CHECK(settings::preferences() == p);  // kept for the next start
  CHECK(s.window.autosaver().intervalSeconds() == 5);
  CHECK_FALSE(s.doc().sessionRenderOptions().previews);

  // The session restarted on one thread renders the same picture.
  const auto frame = test::waitForConvergedFrame(s.window);
  REQUIRE(frame);
  CHECK(frame->blockSize == 1);
  // The statistics follow the new session, whose frames count from 1 again.
  s.window.statsDock()->tick();
  const std::vector<FrameSample> samples = s.window.session().session().samplesSince(0);
  REQUIRE(!samples.empty());
  CHECK(s.window.statsDock()->history().lastNumber() == samples.back().number);
  CHECK(test::compareImages(frame->image, test::renderFromScratch(s.doc().scene(), s.doc().sessionRenderOptions()),
                            1e-3f)
            .fractionOver < 1e-3);

  s.window.action("new")->trigger();
  CHECK(s.doc().scene().settings.accel == AccelKind::Bvh);

  s.window.setPreferences(before);
  CHECK(settings::preferences() == before);
}

}  // namespace hgrid::studio
