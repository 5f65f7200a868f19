#pragma once
// Pictures (PNG, PDF, SVG) are drawn into memory and written with the one safe-write routine
// (hppm/io/SafeWrite.h), like every other file: a full disk never leaves a truncated picture behind a
// success. QtGui + QtSvg only, so the command-line drawers can use it too.

#include <QImage>
#include <QSize>
#include <QString>
#include <functional>
#include <string>

class QPaintDevice;

namespace hppm::ui {

/// Encodes `image` as PNG and writes it; "" or the message naming the file and the cause.
std::string savePng(const QImage& image, const QString& path);
/// Paints a one-page PDF of `size` points (72 dpi) with `paint` (which opens its own painter on the device;
/// false = it could not) and writes it.
std::string savePdf(const QString& path, QSize size, const std::function<bool(QPaintDevice&)>& paint);
/// Paints an SVG of `size` with `paint` (which opens its own painter on the device; false = it could not) and
/// writes it.
std::string saveSvg(const QString& path, QSize size, const QString& title,
                    const std::function<bool(QPaintDevice&)>& paint);

}  // namespace hppm::ui
