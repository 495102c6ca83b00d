cmake_minimum_required(VERSION 3.25)
project(HGridStudio VERSION 0.1 LANGUAGES CXX)

# A Release build unless the caller asks for another.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No fused multiply-add the source does not write: the SIMD kernels are
# checked lane for lane against the scalar ones, which must round alike.
add_compile_options(-ffp-contract=off)

option(HGRID_BUILD_TESTS "Build the Catch2 tests" ON)
option(HGRID_WERROR "Treat warnings as errors" OFF)
# A sanitizer for every target: empty; "address" (AddressSanitizer with
# UndefinedBehaviorSanitizer, any report fatal), which .ci/bootstrap test runs
# the whole suite under; or "thread" (ThreadSanitizer, run by .ci/bootstrap
# test on the session tests; suppressions in .ci/tsan.supp). Both turn
# HGRID_DCHECK on (core/base/check.h).
set(HGRID_SANITIZE "" CACHE STRING "Sanitizer for every target: empty, address or thread")
set_property(CACHE HGRID_SANITIZE PROPERTY STRINGS "" address thread)
if(HGRID_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -g1 -O1)  # -g1: line tables, all a report needs
  add_link_options(-fsanitize=thread)
elseif(HGRID_SANITIZE STREQUAL "address")
  # -g1 (line tables) still names file and line in every report; without the
  # use-after-scope check the Catch2 test files build 2x faster, and without
  # UBSan's vptr check (a type-hash lookup at every member access through a
  # polymorphic pointer: Qt's objects, our Accelerator) a sixth faster still;
  # that keeps this build inside CI's time (reliability.md).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all
    -fno-omit-frame-pointer -fno-sanitize-address-use-after-scope -g1 -O1)
  add_link_options(-fsanitize=address,undefined)
elseif(NOT HGRID_SANITIZE STREQUAL "")
  message(FATAL_ERROR "HGRID_SANITIZE: expected empty, address or thread, got '${HGRID_SANITIZE}'")
endif()

# The fuzz targets of tests/fuzz as libFuzzer binaries (clang only): every
# target is instrumented for coverage, ASan and UBSan (any report fatal), and
# only the engine, the app libraries the targets link and the targets are
# built (no Qt: the studio is not fuzzed). Without it the same targets link
# tests/fuzz/replay_main.cpp and CTest replays their seed corpus.
option(HGRID_FUZZ "Build tests/fuzz as libFuzzer binaries (clang; only core and the fuzz targets)" OFF)
if(HGRID_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HGRID_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-15")
  endif()
  if(NOT HGRID_SANITIZE STREQUAL "")
    message(FATAL_ERROR "HGRID_FUZZ brings its own sanitizers; leave HGRID_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g1 -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings live in one INTERFACE target that every target links privately.
add_library(hgrid_warnings INTERFACE)
target_compile_options(hgrid_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null
  # Designated initialisers leave the other members at their defaults on purpose.
  -Wno-missing-field-initializers)
if(HGRID_WERROR)
  target_compile_options(hgrid_warnings INTERFACE -Werror)
endif()

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
if(HGRID_FUZZ)
  add_subdirectory(core)
  add_subdirectory(app)  # its libraries only (app/CMakeLists.txt stops before the executables)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()
find_package(Qt6 REQUIRED COMPONENTS Widgets Charts Test)

# Precompiled headers: the Qt headers the studio's files include are most
# of their compile time (3.4 s of 5 s for a dock), so each Qt target
# precompiles the common ones once; the test binaries do the same with
# Catch2's header (tests/CMakeLists.txt). With ccache, set
# CCACHE_SLOPPINESS=pch_defines,time_macros so it caches these files too.
option(HGRID_PCH "Precompile the Qt and Catch2 headers" ON)
set(hgrid_qt_pch_headers
  <QAction> <QApplication> <QComboBox> <QDir> <QDockWidget> <QFileInfo> <QFormLayout> <QHBoxLayout>
  <QHeaderView> <QImage> <QLabel> <QLineEdit> <QMainWindow> <QMessageBox> <QObject> <QPainter> <QPointer>
  <QPushButton> <QSettings> <QSpinBox> <QString> <QStringList> <QTimer> <QTreeView> <QUndoStack>
  <QVBoxLayout> <QWidget>)
function(hgrid_precompile_qt target)
  if(HGRID_PCH)
    target_precompile_headers(${target} PRIVATE ${hgrid_qt_pch_headers})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(widgets)
add_subdirectory(app)

if(HGRID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
