// The docks' object names, in one place: QMainWindow::saveState keys the saved layout by them
// (a renamed dock loses its place in every saved session), the window finds its docks by them and
// the scripted `hydroservo --view NAME` brings one to the front.
#pragma once

#include <QString>
#include <QStringList>

namespace hsui::docks {

inline const QString parameters = QStringLiteral("parameters");
inline const QString study = QStringLiteral("study");
inline const QString cursor = QStringLiteral("cursor");
inline const QString friction = QStringLiteral("friction");
inline const QString servo = QStringLiteral("servo");
inline const QString measured = QStringLiteral("measured");
inline const QString marks = QStringLiteral("marks");
inline const QString lesson = QStringLiteral("lesson");

// Every dock, in the order `hydroservo --help` lists them for --view.
inline const QStringList all{servo, cursor, marks, lesson, friction, study, parameters, measured};

} // namespace hsui::docks
