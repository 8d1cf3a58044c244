wellclear_add_service(wellclear-agent wellclear_agent_app
  SOURCES agent_config.cpp autopilot_session.cpp backend.cpp mavlink_backend.cpp mavlink_link.cpp
    vehicle_agent_app.cpp
  PUBLIC wellclear::guidance wellclear::avoidance wellclear::mavlink wellclear::geo
    wellclear::net)
