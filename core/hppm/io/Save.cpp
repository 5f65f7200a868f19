#include "hppm/io/Save.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonParseError>

namespace hppm::io {

WriteOutcome saveFile(const QByteArray& data, const QString& path, const SafeWriteOptions& options) {
    return writeFileSafely(QFile::encodeName(path).toStdString(),
                           std::string_view(data.constData(), static_cast<size_t>(data.size())), options);
}

std::string saveBytes(const QByteArray& data, const QString& path) {
    return saveFile(data, path).message;
}

std::string saveJson(const QByteArray& json, const QString& path) {
    SafeWriteOptions o;
    o.check = [](std::string_view back) -> std::string {
        QJsonParseError e{};
        QJsonDocument::fromJson(QByteArray(back.data(), static_cast<qsizetype>(back.size())), &e);
        return e.error == QJsonParseError::NoError ? std::string() : e.errorString().toStdString();
    };
    return saveFile(json, path, o).message;
}

}  // namespace hppm::io
