# hppm::robot — the CataLyst-5 link: robot profile, joint mapping and checks, the protocol codec, the
# simulated controller, transports, the path sender and the session that owns them. QtCore + QtSerialPort;
# never Qt Widgets. (The in-memory MockTransport is test support: tests/support.)
find_package(Qt6 6.4 REQUIRED COMPONENTS SerialPort)
add_library(hppm_robot STATIC
  RobotProfile.cpp RobotProfile.h
  ProfileJson.cpp ProfileJson.h
  JointPath.cpp JointPath.h
  Protocol.cpp Protocol.h
  SimRobot.cpp SimRobot.h
  Transport.h
  SimSession.cpp SimSession.h
  SimTransport.cpp SimTransport.h
  SerialTransport.cpp SerialTransport.h
  RobotLink.cpp RobotLink.h
  Sender.cpp Sender.h
  RobotSession.cpp RobotSession.h
  PtyServer.cpp PtyServer.h
  Rapl3.cpp Rapl3.h
  PathTiming.cpp PathTiming.h
  Approach.cpp Approach.h
)
add_library(hppm::robot ALIAS hppm_robot)
target_include_directories(hppm_robot PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(hppm_robot PUBLIC hppm_io Qt6::Core Qt6::SerialPort PRIVATE hppm_warnings)
