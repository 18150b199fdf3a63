// RunBar: the controls a study window runs its study with (SweepDialog, MapDialog,
// FrequencyWindow): Run, Cancel, the progress bar and the message line. Each window builds the
// widgets and lays them out its own way; the bar drives them alike.
#pragma once

#include <QString>

class QLabel;
class QProgressBar;
class QPushButton;

namespace hsui {

struct RunBar {
    QPushButton* run = nullptr;
    QPushButton* cancel = nullptr;
    QProgressBar* progress = nullptr;
    QLabel* message = nullptr;

    // Run while idle, Cancel while the study runs.
    void setRunning(bool running) const;
    // done of total on the progress bar.
    void showProgress(int done, int total) const;
    // The message line; an error in red (`errorColour`, a style sheet colour).
    void showMessage(const QString& text, bool error,
                     const QString& errorColour = QStringLiteral("rgb(190, 0, 0)")) const;
    QString messageText() const;
};

} // namespace hsui
