#include "recovery_offer.h"

#include <QDir>
#include <QFile>
#include <QLocale>
#include <QMessageBox>
#include <QPushButton>

#include <algorithm>


namespace hgrid::studio {

std::vector<Leftover> findLeftovers() {
  std::vector<Leftover> leftovers;
  QString folder;
  try {
    folder = recoveryFolder();
  } catch (const std::exception&) {
    return leftovers;  // no folder, so nothing was left in it
  }
  const QDir dir(folder);
  for (const QString& name : dir.entryList({"*.hgrid-recovery"}, QDir::Files)) {
    Leftover leftover;
    leftover.info.file = dir.filePath(name);
    auto lock = std::make_shared<QLockFile>(leftover.info.file + ".lock");
    lock->setStaleLockTime(0);
    if (!lock->tryLock(0)) continue;  // a running studio's document
    leftover.lock = std::move(lock);
    try {
      leftover.info = readRecoveryInfo(leftover.info.file);
    } catch (const std::exception& e) {
      leftover.error = QString::fromUtf8(e.what());
    }
    leftovers.push_back(std::move(leftover));
  }
  std::stable_sort(leftovers.begin(), leftovers.end(), [](const Leftover& a, const Leftover& b) {
    if (a.error.isEmpty() != b.error.isEmpty()) return a.error.isEmpty();
    return a.info.savedAt > b.info.savedAt;
  });
  return leftovers;
}

void discardLeftover(Leftover& leftover) {
  QFile::remove(leftover.info.file);
  if (leftover.lock) leftover.lock->unlock();
  leftover.lock.reset();
}

RecoveryChoice askAboutLeftover(QWidget* parent, const Leftover& leftover) {
  QMessageBox box(parent);
  box.setIcon(QMessageBox::Warning);
  box.setWindowTitle(QObject::tr("Recover unsaved work"));
  QPushButton* recover = nullptr;
  if (leftover.error.isEmpty()) {
    const RecoveryInfo& info = leftover.info;
    box.setText(QObject::tr("HGrid Studio did not close normally. '%1' has changes from %2 that were not saved.")
                    .arg(info.displayName, QLocale().toString(info.savedAt.toLocalTime(), QLocale::LongFormat)));
    box.setInformativeText(
        (info.objects == 1 ? QObject::tr("1 object") : QObject::tr("%1 objects").arg(info.objects)) + "; " +
        (info.originalPath.isEmpty() ? QObject::tr("never saved") : QObject::tr("saved before as %1").arg(info.originalPath)));
    recover = box.addButton(QObject::tr("&Recover"), QMessageBox::AcceptRole);
  } else {
    box.setText(QObject::tr("A recovery file was left by HGrid Studio but cannot be read."));
    box.setInformativeText(leftover.error);
  }
  QPushButton* discard = box.addButton(QObject::tr("&Discard"), QMessageBox::DestructiveRole);
  QPushButton* later = box.addButton(QObject::tr("&Later"), QMessageBox::RejectRole);
  box.setDefaultButton(recover ? recover : later);
  box.setEscapeButton(later);
  box.exec();
  if (recover && box.clickedButton() == recover) return RecoveryChoice::Recover;
  return box.clickedButton() == discard ? RecoveryChoice::Discard : RecoveryChoice::Later;
}

bool offerLeftovers(const LeftoverRecovery& recover, const RecoveryChooser& choose) {
  for (Leftover& leftover : findLeftovers()) {
    switch (choose(leftover)) {
      case RecoveryChoice::Recover:
        if (leftover.error.isEmpty() && recover(leftover)) return true;
        break;  // not recovered: the file stays, and the next one is offered
      case RecoveryChoice::Discard:
        discardLeftover(leftover);
        break;
      case RecoveryChoice::Later:
        break;
    }
  }
  return false;
}

}  // namespace hgrid::studio
