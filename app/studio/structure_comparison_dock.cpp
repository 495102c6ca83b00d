#include "structure_comparison_dock.h"

#include <QClipboard>
#include <QComboBox>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>

#include "accel/accelerator.h"
#include "comparison_runner.h"
#include "render/frame.h"
#include "scene_document.h"

namespace hgrid::studio {

namespace {

constexpr int kViewMaxSide = 512;  // the view's rays, at most this many a side: a run takes seconds
constexpr int kRepeats = 3;         // timed runs of each figure, as bench --quick

// Three significant digits down to microseconds (an hgrid update takes a few).
QString milliseconds(double ms) {
  if (ms >= 100.0) return QString::number(ms, 'f', 0);
  if (ms >= 1.0) return QString::number(ms, 'f', ms >= 10.0 ? 1 : 2);
  return QString::number(ms, 'g', 3);
}
QString mrays(double value) { return QString::number(value, 'f', 2); }
QString kibibytes(std::uint64_t bytes) { return QString::number(double(bytes) / 1024.0, 'f', 1); }
QString count(std::uint64_t n) { return QString::number(n); }

// A CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180).
QString csvField(QString text) {
  if (!text.contains(',') && !text.contains('"') && !text.contains('\n') && !text.contains('\r')) return text;
  return '"' + text.replace('"', "\"\"") + '"';
}

}  // namespace

ComparisonRequest comparisonRequestOf(const SceneDocument& document, const Frame* latest) {
  ComparisonRequest request;
  request.scene = document.scene();
  const RenderOptions options = document.sessionRenderOptions();
  request.camera = latest ? latest->camera : document.scene().camera;
  request.width = latest ? latest->image.width : options.width;
  request.height = latest ? latest->image.height : options.height;
  request.maxSide = kViewMaxSide;
  request.moved = document.selection();
  request.repeats = kRepeats;
  return request;
}

StructureComparisonDock::StructureComparisonDock(std::function<ComparisonRequest()> requestSource, QWidget* parent)
    : QDockWidget(tr("Structure Comparison"), parent), m_requestSource(std::move(requestSource)) {
  setObjectName("structureComparisonDock");
  m_runner = new ComparisonRunner(this);

  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* controls = new QHBoxLayout;
  m_size = new QComboBox(body);
  m_size->setObjectName("comparisonRaySize");
  m_size->addItem(tr("Rays of the view (at most %1 a side)").arg(kViewMaxSide), 0);
  m_size->addItem(tr("256 × 256 (as bench --quick)"), 256);
  m_size->addItem(tr("512 × 512 (as bench)"), 512);
  m_run = new QPushButton(tr("Run"), body);
  m_run->setObjectName("comparisonRun");
  m_cancel = new QPushButton(tr("Cancel"), body);
  m_cancel->setObjectName("comparisonCancel");
  m_copy = new QPushButton(tr("Copy as CSV"), body);
  m_copy->setObjectName("comparisonCopyCsv");
  m_progress = new QProgressBar(body);
  m_progress->setObjectName("comparisonProgress");
  m_progress->setTextVisible(true);
  controls->addWidget(m_size);
  controls->addWidget(m_run);
  controls->addWidget(m_cancel);
  controls->addWidget(m_progress, 1);
  controls->addWidget(m_copy);
  m_setup = new QLabel(tr("Run measures every structure on the scene and the view as they are now."), body);
  m_setup->setObjectName("comparisonSetup");
  m_setup->setWordWrap(true);
  m_setup->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_table = new QTableWidget(0, ColumnCount, body);
  m_table->setObjectName("comparisonTable");
  m_table->setHorizontalHeaderLabels({tr("structure"), tr("build (ms)"), tr("update selection (ms)"),
                                      tr("primary (Mrays/s)"), tr("shadow (Mrays/s)"), tr("memory (KiB)"),
                                      tr("checked rays"), tr("mismatches"), tr("ambiguous"), tr("ties")});
  m_table->horizontalHeaderItem(MemoryColumn)
      ->setToolTip(tr("The structure's own memory (AccelStats::memoryBytes). A mesh's BVH belongs to the mesh, shared "
                      "by its instances, and is not counted; Embree's figure includes its own copy of the mesh."));
  m_table->horizontalHeaderItem(UpdateColumn)
      ->setToolTip(tr("update() of every selected object and commit(), after the objects moved a small step, and "
                      "again after they moved back: the median."));
  m_table->horizontalHeaderItem(MismatchColumn)
      ->setToolTip(tr("Closest hits and any hits that disagree with brute force, by the rule of hgrid check."));
  m_table->horizontalHeaderItem(AmbiguousColumn)
      ->setToolTip(tr("Embree only: answers decided by one rounding, where its kernels and ours may both be right."));
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->setSelectionMode(QAbstractItemView::NoSelection);
  m_table->verticalHeader()->hide();
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addLayout(controls);
  layout->addWidget(m_setup);
  layout->addWidget(m_table, 1);
  setWidget(body);

  connect(m_run, &QPushButton::clicked, this, &StructureComparisonDock::run);
  connect(m_cancel, &QPushButton::clicked, m_runner, &ComparisonRunner::cancel);
  connect(m_copy, &QPushButton::clicked, this, [this] { QGuiApplication::clipboard()->setText(csv()); });
  connect(m_runner, &ComparisonRunner::runStarted, this, &StructureComparisonDock::onRunStarted);
  connect(m_runner, &ComparisonRunner::setupReady, this, &StructureComparisonDock::onSetup);
  connect(m_runner, &ComparisonRunner::progressed, this, &StructureComparisonDock::onProgress);
  connect(m_runner, &ComparisonRunner::runFinished, this, &StructureComparisonDock::onFinished);
  connect(m_runner, &ComparisonRunner::runFailed, this, &StructureComparisonDock::onFailed);
  setRunning(false);
}

StructureComparisonDock::~StructureComparisonDock() = default;  // the runner, a child, cancels and joins

void StructureComparisonDock::run() {
  ComparisonRequest request = m_requestSource();
  if (const int side = m_size->currentData().toInt(); side > 0) {
    request.width = request.height = side;
    request.maxSide = side;
  }
  m_runner->start(std::move(request));
}

bool StructureComparisonDock::running() const { return m_runner->busy(); }

void StructureComparisonDock::setRunning(bool running) {
  m_cancel->setEnabled(running);
  m_progress->setVisible(running);
  m_copy->setEnabled(!running && m_table->rowCount() > 0);
}

int StructureComparisonDock::rowOf(AccelKind kind) const {
  const auto& kinds = comparedAccelKinds();
  return int(std::find(kinds.begin(), kinds.end(), kind) - kinds.begin());
}

void StructureComparisonDock::onRunStarted() {
  m_progress->setRange(0, 1);
  m_progress->setValue(0);
  m_progress->setFormat(tr("starting"));
  m_setup->setText(tr("Making the rays and brute force's answers to them…"));
  const auto& kinds = comparedAccelKinds();
  m_table->clearContents();
  m_table->setRowCount(int(kinds.size()));
  for (int r = 0; r < int(kinds.size()); ++r) {
    m_table->setItem(r, StructureColumn, new QTableWidgetItem(QString::fromUtf8(accelName(kinds[r]).data())));
    for (int c = BuildColumn; c < ColumnCount; ++c) m_table->setItem(r, c, new QTableWidgetItem);
  }
  setRunning(true);
}

void StructureComparisonDock::onProgress(const ComparisonProgress& progress) {
  m_progress->setRange(0, progress.total);
  m_progress->setValue(progress.done);
  m_progress->setFormat(QString::fromStdString(progress.step) + " (%p%)");
}

void StructureComparisonDock::onSetup(const ComparisonSetup& setup) {
  QString text = tr("%1 × %2 rays: %3 primary + %4 shadow rays to %5 point lights · traced on %6 threads · ")
                     .arg(setup.width)
                     .arg(setup.height)
                     .arg(setup.primaryRays)
                     .arg(setup.shadowRays)
                     .arg(setup.pointLights)
                     .arg(setup.threads);
  text += setup.checkStride == 1
              ? tr("brute force answered every ray (%1 s)").arg(setup.oracleMs * 1e-3, 0, 'f', 1)
              : tr("brute force answered every %1th ray, %2 of them (%3 s)")
                    .arg(setup.checkStride)
                    .arg(setup.checkedRays)
                    .arg(setup.oracleMs * 1e-3, 0, 'f', 1);
  const QString moved = setup.moved == 1 ? tr("the selected object") : tr("%1 selected objects").arg(setup.moved);
  text += setup.moved > 0 ? tr(" · update: %1 moved %2 along x, then back, update + commit each")
                                .arg(moved)
                                .arg(setup.stepLength, 0, 'g', 3)
                          : tr(" · update: nothing selected");
  text += tr(" · each time the median of %1 runs after a warm-up, the structures interleaved").arg(setup.repeats);
  m_setup->setText(text);
}

void StructureComparisonDock::showRow(const StructureRow& row, const ComparisonSetup& setup) {
  const int r = rowOf(row.kind);
  const auto set = [&](int column, const QString& text) { m_table->item(r, column)->setText(text); };
  if (!row.failure.empty()) {
    set(BuildColumn, tr("failed: %1").arg(QString::fromUtf8(row.failure.c_str())));
    for (int c = UpdateColumn; c < CheckedColumn; ++c) set(c, tr("—"));
  } else {
    set(BuildColumn, milliseconds(row.buildMs));
    set(UpdateColumn, row.updateMs ? milliseconds(*row.updateMs) : tr("no selection"));
    set(PrimaryColumn, mrays(row.primaryMrays));
    set(ShadowColumn, row.shadowMrays ? mrays(*row.shadowMrays)
                      : setup.pointLights == 0 ? tr("no point lights")
                                               : tr("no shadow rays"));
    set(MemoryColumn, kibibytes(row.memoryBytes));
  }
  set(CheckedColumn, count(row.checkedRays));
  set(MismatchColumn, count(row.mismatches));
  set(AmbiguousColumn, count(row.ambiguous));
  set(TieColumn, count(row.ties));
  if (row.mismatches > 0) {
    QTableWidgetItem* item = m_table->item(r, MismatchColumn);
    item->setForeground(QColor(0xd0, 0x40, 0x40));
    QFont bold = item->font();
    bold.setBold(true);
    item->setFont(bold);
  }
}

void StructureComparisonDock::onFinished(const ComparisonResult& result) {
  if (result.cancelled) {
    m_setup->setText(tr("Cancelled."));
    m_table->setRowCount(0);
  }
  for (const StructureRow& row : result.rows) showRow(row, result.setup);
  setRunning(m_runner->busy());
}

void StructureComparisonDock::onFailed(const QString& why) {
  m_setup->setText(tr("The comparison failed: %1").arg(why));
  m_table->setRowCount(0);
  setRunning(m_runner->busy());
}

QString StructureComparisonDock::csv() const {
  QStringList lines;
  QStringList fields;
  for (int c = 0; c < m_table->columnCount(); ++c) fields << csvField(m_table->horizontalHeaderItem(c)->text());
  lines << fields.join(',');
  for (int r = 0; r < m_table->rowCount(); ++r) {
    fields.clear();
    for (int c = 0; c < m_table->columnCount(); ++c) {
      const QTableWidgetItem* item = m_table->item(r, c);
      fields << csvField(item ? item->text() : QString());
    }
    lines << fields.join(',');
  }
  return lines.join("\r\n") + "\r\n";
}

}  // namespace hgrid::studio
