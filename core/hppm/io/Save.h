#pragma once
// Qt-facing entry points to the one safe-write routine (hppm/io/SafeWrite.h): every file the project writes
// goes through one of these or through writeFileSafely itself.

#include <QByteArray>
#include <QString>
#include <string>

#include "hppm/io/SafeWrite.h"

namespace hppm::io {

/// writeFileSafely on a Qt path (encoded as the file system expects).
WriteOutcome saveFile(const QByteArray& data, const QString& path, const SafeWriteOptions& options = {});
/// The same, "" on success or the message naming the file, the cause and the step.
std::string saveBytes(const QByteArray& data, const QString& path);
/// saveBytes for JSON documents: the bytes read back must parse as JSON before the file is replaced.
std::string saveJson(const QByteArray& json, const QString& path);

}  // namespace hppm::io
