#pragma once
// What a simulated robot was told to move: its executed "ma ..." command lines, in order (the tests compare
// them with what the sender should have sent).

#include <QString>
#include <QStringList>
#include <string>

#include "hppm/robot/SimRobot.h"

namespace hppm::test {

inline QStringList maOf(const robot::SimRobot& r) {
    QStringList out;
    for (const std::string& l : r.executed()) {
        if (l.rfind("ma ", 0) == 0) out << QString::fromStdString(l);
    }
    return out;
}

}  // namespace hppm::test
