// The export dialogs and the export-folder rule (see exportdialog.hpp).
#include "io/exportdialog.hpp"

#include "appsettings.hpp"
#include "atomic_file.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QMimeDatabase>

namespace hsui {

namespace {

// The MIME type a regular file's name implies (the glob of the shared MIME database); invalid
// when the name says nothing. Name only: QMimeDatabase::mimeTypeForFile would read the file.
QMimeType mimeTypeByName(const QFileInfo& info)
{
    const QList<QMimeType> types = QMimeDatabase().mimeTypesForFileName(info.fileName());
    return types.isEmpty() ? QMimeType() : types.front();
}

QString text(const char* source)
{
    return QCoreApplication::translate("MetadataIconProvider", source);
}

bool isVirtual(const QString& folder)
{
    return hs::isVirtualFileSystem(std::filesystem::path(QFile::encodeName(folder).toStdString()));
}

// One provider for every dialog: QFileDialog does not take ownership of it.
MetadataIconProvider& sharedProvider()
{
    static MetadataIconProvider provider;
    return provider;
}

} // namespace

QIcon MetadataIconProvider::icon(const QFileInfo& info) const
{
    if (info.isRoot())
        return icon(Drive);
    if (info.isDir())
        return icon(Folder);
    if (info.isFile()) {
        const QMimeType type = mimeTypeByName(info);
        if (type.isValid()) {
            const QIcon themed = QIcon::fromTheme(type.iconName(), QIcon::fromTheme(type.genericIconName()));
            if (!themed.isNull())
                return themed;
        }
    }
    return icon(File);
}

QString MetadataIconProvider::type(const QFileInfo& info) const
{
    if (info.isRoot())
        return text("Drive");
    if (info.isDir())
        return text("Folder");
    if (!info.isFile())
        return text("Special file");
    const QMimeType type = mimeTypeByName(info);
    if (type.isValid() && !type.comment().isEmpty())
        return type.comment();
    return info.suffix().isEmpty() ? text("File") : text("%1 File").arg(info.suffix().toUpper());
}

bool unsuitableExportFolder(const QString& folder)
{
    const QFileInfo info(folder);
    return folder.isEmpty() || !info.isDir() || isVirtual(info.absoluteFilePath());
}

QString exportStartFolder()
{
    const QString remembered = AppSettings::exportFolder();
    return unsuitableExportFolder(remembered) ? QDir::homePath() : remembered;
}

void rememberExportFolder(const QString& writtenPath)
{
    const QFileInfo info(writtenPath);
    const QString folder = info.isDir() ? info.absoluteFilePath() : info.absolutePath();
    if (!unsuitableExportFolder(folder))
        AppSettings::setExportFolder(folder);
}

void makeListingSafe(QFileDialog& dialog)
{
    dialog.setIconProvider(&sharedProvider());
}

QString askSavePath(QWidget* parent, const QString& caption, const QString& suggestedName, const QString& filter)
{
    QFileDialog dialog(parent, caption, exportStartFolder(), filter);
    makeListingSafe(dialog);
    dialog.setAcceptMode(QFileDialog::AcceptSave);
    dialog.setFileMode(QFileDialog::AnyFile);
    dialog.selectFile(suggestedName);
    if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty())
        return {};
    return dialog.selectedFiles().front();
}

QString askExportFolder(QWidget* parent, const QString& caption)
{
    QFileDialog dialog(parent, caption, exportStartFolder());
    makeListingSafe(dialog);
    dialog.setFileMode(QFileDialog::Directory);
    dialog.setOption(QFileDialog::ShowDirsOnly);
    if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty())
        return {};
    return dialog.selectedFiles().front();
}

} // namespace hsui
