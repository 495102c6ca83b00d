// Finding what a crash left and offering it: a
// recovery file whose lock nobody holds (its studio died: kill -9, a crash,
// a power cut) is a leftover. At start the studio offers each one, newest
// first, with its time and object count: Recover opens it in the window
// (modified, with its original path), Discard deletes it, Later leaves it
// for the next start. The lock is held while a leftover is offered, so two
// studios starting at once never offer the same file.
#pragma once

#include <QLockFile>
#include <QString>

#include <functional>
#include <memory>
#include <vector>

#include "recovery_file.h"

class QWidget;

namespace hgrid::studio {

struct Leftover {
  RecoveryInfo info;
  QString error;  // set when the file cannot be read: it can only be discarded or left
  std::shared_ptr<QLockFile> lock;
};

// The leftovers in the recovery folder, newest first (unreadable ones last).
std::vector<Leftover> findLeftovers();

// Deletes a leftover's file (and its lock).
void discardLeftover(Leftover& leftover);

enum class RecoveryChoice { Recover, Discard, Later };
using RecoveryChooser = std::function<RecoveryChoice(const Leftover&)>;

// The dialog the studio asks with (Recover, Discard, Later), over `parent`.
RecoveryChoice askAboutLeftover(QWidget* parent, const Leftover& leftover);

// Offers every leftover in turn; the first one `recover` opens (the main
// window's recover()) ends the offer (the rest stay for the next start).
// Returns whether one was recovered.
using LeftoverRecovery = std::function<bool(Leftover&)>;
bool offerLeftovers(const LeftoverRecovery& recover, const RecoveryChooser& choose);

}  // namespace hgrid::studio
