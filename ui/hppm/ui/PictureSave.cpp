#include "hppm/ui/PictureSave.h"

#include <QBuffer>
#include <QPageSize>
#include <QPdfWriter>
#include <QSvgGenerator>

#include "hppm/io/Save.h"

namespace hppm::ui {

std::string savePng(const QImage& image, const QString& path) {
    if (image.isNull()) return path.toStdString() + ": not saved: there is no picture to save";
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    if (!image.save(&buffer, "PNG"))
        return path.toStdString() + ": not saved: the picture could not be encoded";
    return io::saveBytes(bytes, path);
}

std::string savePdf(const QString& path, QSize size, const std::function<bool(QPaintDevice&)>& paint) {
    QByteArray bytes;
    {
        QBuffer buffer(&bytes);
        buffer.open(QIODevice::WriteOnly);
        QPdfWriter w(&buffer);
        w.setPageSize(QPageSize(QSizeF(size), QPageSize::Point));
        w.setPageMargins(QMarginsF(0, 0, 0, 0));
        w.setResolution(72);
        if (!paint(w)) return path.toStdString() + ": not saved: the PDF could not be drawn";
    }
    return io::saveBytes(bytes, path);
}

std::string saveSvg(const QString& path, QSize size, const QString& title,
                    const std::function<bool(QPaintDevice&)>& paint) {
    QByteArray bytes;
    {
        QBuffer buffer(&bytes);
        buffer.open(QIODevice::WriteOnly);
        QSvgGenerator g;
        g.setOutputDevice(&buffer);
        g.setSize(size);
        g.setViewBox(QRect(QPoint(0, 0), size));
        if (!title.isEmpty()) g.setTitle(title);
        if (!paint(g)) return path.toStdString() + ": not saved: the SVG could not be drawn";
    }
    return io::saveBytes(bytes, path);
}

}  // namespace hppm::ui
