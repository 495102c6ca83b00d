// The structure comparison dock (Tools > Compare Structures…): speed beside
// error, for the scene as it is and the view as it is shown. Run asks the
// window for a request (the scene, the latest frame's camera and size, the
// selection) and hands it to a ComparisonRunner, so the GUI never waits; a
// progress bar names the step going on (the structures are timed
// interleaved, so the rows come together at the end), then the table shows
// a row per structure in the engine's order (comparedAccelKinds): build and
// update times, Mrays/s of primary and shadow rays, memory, and the
// mismatches, ambiguous answers and ties against brute force. A line above
// the table says what was fired: the ray
// grid (the view's size, at most 512 a side, or the bench's square sizes),
// the rays, the threads, how much brute force answered and what moved.
// Copy as CSV puts the table's cells, headers first, on the clipboard.
#pragma once

#include <QDockWidget>

#include <functional>

#include "check/structure_comparison.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace hgrid {
struct Frame;
}

namespace hgrid::studio {

class ComparisonRunner;
class SceneDocument;

// What the window shows now, as a comparison request: the document's scene
// and selection, the latest frame's camera and size (else the document's).
ComparisonRequest comparisonRequestOf(const SceneDocument& document, const hgrid::Frame* latest);

class StructureComparisonDock : public QDockWidget {
  Q_OBJECT

 public:
  enum Column {
    StructureColumn,
    BuildColumn,
    UpdateColumn,
    PrimaryColumn,
    ShadowColumn,
    MemoryColumn,
    CheckedColumn,
    MismatchColumn,
    AmbiguousColumn,
    TieColumn,
    ColumnCount
  };

  // `requestSource` gives the request of a run, on the GUI thread.
  explicit StructureComparisonDock(std::function<ComparisonRequest()> requestSource, QWidget* parent = nullptr);
  ~StructureComparisonDock() override;

  void run();  // a run going is cancelled and this one starts after it
  bool running() const;
  QTableWidget* table() const { return m_table; }
  QString csv() const;  // the table as CSV (RFC 4180), the header row first

 private:
  void onRunStarted();
  void onSetup(const ComparisonSetup& setup);
  void onProgress(const ComparisonProgress& progress);
  void showRow(const StructureRow& row, const ComparisonSetup& setup);
  void onFinished(const ComparisonResult& result);
  void onFailed(const QString& why);
  void setRunning(bool running);
  int rowOf(AccelKind kind) const;

  std::function<ComparisonRequest()> m_requestSource;
  ComparisonRunner* m_runner = nullptr;
  QComboBox* m_size = nullptr;
  QPushButton* m_run = nullptr;
  QPushButton* m_cancel = nullptr;
  QPushButton* m_copy = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel* m_setup = nullptr;
  QTableWidget* m_table = nullptr;
};

}  // namespace hgrid::studio
