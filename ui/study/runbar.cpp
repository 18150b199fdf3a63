// The controls of a study window (see runbar.hpp).
#include "study/runbar.hpp"

#include <QLabel>
#include <QProgressBar>
#include <QPushButton>

namespace hsui {

void RunBar::setRunning(bool running) const
{
    run->setEnabled(!running);
    cancel->setEnabled(running);
}

void RunBar::showProgress(int done, int total) const
{
    progress->setRange(0, total);
    progress->setValue(done);
}

void RunBar::showMessage(const QString& text, bool error, const QString& errorColour) const
{
    message->setStyleSheet(error ? QStringLiteral("color: ") + errorColour : QString());
    message->setText(text);
}

QString RunBar::messageText() const
{
    return message->text();
}

} // namespace hsui
