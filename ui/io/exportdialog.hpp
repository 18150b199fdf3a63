// The file dialogs of every export (run CSV, plots, family files and figure, frequency response)
// and the one rule for the export folder the GUI remembers between sessions:
//
//   start    a dialog opens in the remembered folder if it still is a folder and not on a virtual
//            file system (/proc, /sys, ...); otherwise in the home folder
//   remember a folder is remembered only after a successful write into it, and never one on a
//            virtual file system (a failed export to /proc/x.csv changes nothing)
//   listing  every dialog gets an icon provider that classifies entries by name and QFileInfo
//            only. Qt's own provider (QAbstractFileIconProvider::type, called on the GUI thread by
//            QFileSystemModel when the widget-based dialog lists a folder) asks QMimeDatabase,
//            which reads the contents of every regular file whose name does not decide its type:
//            in /proc that read of /proc/kmsg blocks the GUI thread for good (seen with Qt 6.4.2).
//            With this provider a listing never opens a file, whatever the folder holds.
#pragma once

#include <QFileIconProvider>
#include <QString>

class QFileDialog;
class QWidget;

namespace hsui {

// Icons and type names from the name and the file's metadata only; never opens an entry. A regular
// file gets the icon and name of the MIME type its name implies, anything else that is not a folder
// (a FIFO, a device, a socket) the generic file icon and the type "Special file".
class MetadataIconProvider : public QFileIconProvider {
public:
    using QFileIconProvider::icon;
    QIcon icon(const QFileInfo& info) const override;
    QString type(const QFileInfo& info) const override;
};

// The folder an export dialog starts in (see the rule above).
QString exportStartFolder();
// Remember the folder of `writtenPath` (a file, or the folder of a family export) after a
// successful write; a folder on a virtual file system is not remembered.
void rememberExportFolder(const QString& writtenPath);
// True when `folder` must never be offered or remembered: missing, not a folder, or virtual.
bool unsuitableExportFolder(const QString& folder);

// Give a dialog the metadata-only icon provider (every dialog of the program goes through here).
void makeListingSafe(QFileDialog& dialog);

// A save path chosen in a dialog that starts at exportStartFolder()/suggestedName; empty when
// cancelled. The caller writes, and calls rememberExportFolder only when that succeeded.
QString askSavePath(QWidget* parent, const QString& caption, const QString& suggestedName, const QString& filter);
// A folder chosen in a dialog that starts at exportStartFolder(); empty when cancelled.
QString askExportFolder(QWidget* parent, const QString& caption);

} // namespace hsui
