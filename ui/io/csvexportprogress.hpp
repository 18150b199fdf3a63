// File > Export CSV and scenario: the history as it is now, written by a CsvExport on its thread
// behind a progress dialog that can cancel it (shown only when the writing takes longer than a
// moment; window-modal, so the plots go on).
#pragma once

#include <QString>

class QWidget;

namespace hsui {

class CsvExport;
class SimController;

// The export of the controller's history to `path`, not yet started (connect to its finished(),
// then start() it); its progress dialog goes with it. `note`: what the user should know about the
// file (a history that the CLI cannot reproduce as it stands), else empty.
CsvExport* prepareCsvExport(SimController& controller, const QString& path, QWidget& window, QString& note);

} // namespace hsui
