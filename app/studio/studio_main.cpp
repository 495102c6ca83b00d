// hgrid-studio [SCENE] [--screenshot FILE [--spp N]] [--autosave-interval S]
//
// Opens SCENE (a .hgrid project, a mesh file, builtin:NAME; the sphereflake
// when none is given) in the studio's window, then offers whatever a crashed
// studio left to recover (recovery_offer.h). With --screenshot it waits
// until the frame has N samples per pixel (8 by default) at the viewport's
// size, grabs the whole window into FILE and exits 0 (offering nothing); it
// exits 1 with a message when the scene cannot be loaded or no such frame
// comes within a minute. A project's missing mesh files open as
// placeholders, each named in a warning (on stderr and in the window).
// --autosave-interval overrides the preference for this run. The hidden
// --test-move-objects N is the recovery test's hook: it moves each of the
// first N objects by +1 along x, one undo step each, and says so on stdout.
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMessageBox>
#include <QTimer>

#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "accel/kernels/simd_path.h"
#include "base/memory_policy.h"
#include "io/import_worker.h"
#include "document_commands.h"
#include "autosaver.h"
#include "main_window.h"
#include "missing_mesh_notice.h"
#include "recovery_offer.h"
#include "scene_loader.h"
#include "session_host.h"
#include "studio_settings.h"
#include "viewport_widget.h"

namespace {

constexpr int kScreenshotTimeoutMs = 60'000;
constexpr const char* kDefaultScene = "builtin:sphereflake";

// Polls the viewport's frame until it is what the screenshot needs; says how
// long the first frame of the viewport's size and the wanted samples took.
void scheduleScreenshot(hgrid::studio::MainWindow& window, const QString& file, int spp) {
  struct State {
    QElapsedTimer clock;
    bool firstShown = false;
  };
  auto state = std::make_shared<State>();
  state->clock.start();
  const auto atViewportSize = [&window](const hgrid::Frame& frame) {
    const QSize wanted = window.viewport()->wantedRenderSize();
    return frame.image.width == wanted.width() && frame.image.height == wanted.height();
  };
  QObject::connect(&window.session(), &hgrid::studio::SessionHost::frameReady, &window,
                   [state, atViewportSize](const std::shared_ptr<const hgrid::Frame>& frame) {
                     if (state->firstShown || !atViewportSize(*frame)) return;
                     state->firstShown = true;
                     std::cout << "hgrid-studio: first frame at " << frame->image.width << "x" << frame->image.height
                               << " in " << state->clock.elapsed() << " ms (1/" << frame->blockSize << " preview)\n";
                   });
  auto* timer = new QTimer(&window);
  QObject::connect(timer, &QTimer::timeout, &window, [&window, file, spp, timer, state, atViewportSize] {
    const auto& frame = window.viewport()->frame();
    if (frame && frame->samplesPerPixel >= spp && atViewportSize(*frame)) {
      timer->stop();
      std::cout << "hgrid-studio: " << spp << " spp at " << frame->image.width << "x" << frame->image.height << " in "
                << state->clock.elapsed() << " ms\n";
      if (!window.grab().save(file)) {
        std::cerr << "hgrid-studio: cannot write " << file.toStdString() << "\n";
        QApplication::exit(1);
        return;
      }
      std::cout << "hgrid-studio: wrote " << file.toStdString() << "\n";
      QApplication::exit(0);
    } else if (state->clock.elapsed() > kScreenshotTimeoutMs) {
      timer->stop();
      std::cerr << "hgrid-studio: no frame with " << spp << " samples per pixel within a minute\n";
      QApplication::exit(1);
    }
  });
  timer->start(20);
}

// The recovery test's edits, through the same undo commands as the mouse.
void moveFirstObjects(hgrid::studio::MainWindow& window, int count) {
  hgrid::studio::SceneDocument& document = window.document();
  const int n = std::min<int>(count, int(document.scene().objects.size()));
  for (int i = 0; i < n; ++i) {
    const hgrid::SceneObject& o = document.scene().objects[std::size_t(i)];
    hgrid::Transform moved = o.transform;
    moved.translation.x += 1.0f;
    hgrid::studio::pushTransforms(document, {{o.id, moved}}, hgrid::studio::newInteraction());
  }
  std::cout << "hgrid-studio: moved " << n << " objects" << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  // The studio's own executable is its import worker (io/import_worker.h): a
  // mesh file that crashes Assimp costs an error message, not the editor.
  if (const std::optional<int> code = hgrid::runImportWorkerIfAsked(argc, argv)) return *code;
  hgrid::returnLargeBlocksToTheSystem();
  // A file size limit makes a save fail with "File too large" (and the
  // document stay modified) instead of killing the studio.
  std::signal(SIGXFSZ, SIG_IGN);
  QApplication app(argc, argv);
  QApplication::setOrganizationName("HGrid");
  QApplication::setApplicationName("HGrid Studio");
  const hgrid::ImportWorker importWorker{QCoreApplication::applicationFilePath().toStdString(), {}};

  QCommandLineParser parser;
  parser.setApplicationDescription("HGrid Studio: a scene editor on a progressive ray tracer");
  parser.addHelpOption();
  parser.addPositionalArgument("scene", "A .hgrid project, a mesh file or builtin:NAME (default builtin:sphereflake)");
  const QCommandLineOption screenshot("screenshot", "Write a picture of the window to FILE and exit.", "FILE");
  const QCommandLineOption sppOption("spp", "Samples per pixel the screenshot waits for (default 8).", "N", "8");
  const QCommandLineOption autosaveOption("autosave-interval",
                                          "Autosave every S seconds in this run (0: never), whatever the preference.",
                                          "S");
  QCommandLineOption testMoves("test-move-objects", "Test hook: move the first N objects by +1 along x.", "N");
  testMoves.setFlags(QCommandLineOption::HiddenFromHelp);
  parser.addOption(screenshot);
  parser.addOption(sppOption);
  parser.addOption(autosaveOption);
  parser.addOption(testMoves);
  parser.process(app);

  try {
    hgrid::activeSimdPath();  // a bad HGRID_SIMD is refused before any window opens
  } catch (const std::invalid_argument& e) {
    std::cerr << "hgrid-studio: " << e.what() << "\n";
    return 1;
  }
  const QString spec = parser.positionalArguments().value(0, kDefaultScene);
  bool sppOk = false;
  const int spp = parser.value(sppOption).toInt(&sppOk);
  if (!sppOk || spp < 1 || spp > 65536) {
    std::cerr << "hgrid-studio: --spp must be an integer in [1, 65536]\n";
    return 1;
  }
  const bool grabbing = parser.isSet(screenshot);
  std::optional<int> autosaveSeconds;
  if (parser.isSet(autosaveOption)) {
    bool ok = false;
    autosaveSeconds = parser.value(autosaveOption).toInt(&ok);
    if (!ok || *autosaveSeconds < 0 || *autosaveSeconds > 24 * 3600) {
      std::cerr << "hgrid-studio: --autosave-interval must be an integer number of seconds in [0, 86400]\n";
      return 1;
    }
  }

  hgrid::cli::EditableScene loaded;
  QString path;
  try {
    loaded = hgrid::cli::loadSceneForEditing(spec.toStdString(), importWorker);
    if (spec.endsWith(".hgrid", Qt::CaseInsensitive)) path = QFileInfo(spec).absoluteFilePath();
    if (!spec.startsWith("builtin:")) hgrid::studio::settings::addRecentFile(spec);  // as File → Open does
  } catch (const std::exception& e) {
    std::cerr << "hgrid-studio: " << e.what() << "\n";
    if (grabbing) return 1;
    QMessageBox::critical(nullptr, "HGrid Studio", QString("Cannot open %1:\n%2").arg(spec, e.what()));
    loaded.scene = hgrid::cli::loadSceneSpec(kDefaultScene);
  }
  for (const std::string& warning : loaded.warnings) std::cerr << "hgrid-studio: warning: " << warning << "\n";

  try {
    hgrid::studio::MainWindow window(std::move(loaded.scene), path);
    window.setImportWorker(importWorker);
    if (grabbing) {
      hgrid::RenderOptions options = window.document().renderOptions();
      options.spp = std::max(options.spp, spp);
      window.document().setRenderOptions(options);
      scheduleScreenshot(window, parser.value(screenshot), spp);
    }
    if (autosaveSeconds) window.autosaver().setIntervalSeconds(*autosaveSeconds);
    window.show();
    window.missingMeshNotice()->showWarnings(spec, loaded.warnings);
    if (!grabbing)
      QTimer::singleShot(0, &window, [&window] {
        hgrid::studio::offerLeftovers(
            [&window](hgrid::studio::Leftover& leftover) { return window.recover(leftover); },
            [&window](const hgrid::studio::Leftover& leftover) { return hgrid::studio::askAboutLeftover(&window, leftover); });
      });
    if (parser.isSet(testMoves))
      QTimer::singleShot(0, &window, [&window, n = parser.value(testMoves).toInt()] { moveFirstObjects(window, n); });
    return app.exec();
  } catch (const std::exception& e) {
    std::cerr << "hgrid-studio: " << e.what() << "\n";
    return 1;
  }
}
