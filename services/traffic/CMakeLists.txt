wellclear_add_service(wellclear-traffic wellclear_traffic_app
  SOURCES traffic_config.cpp sbs_emitter.cpp surveillance_emitters.cpp
    traffic_app.cpp
  PUBLIC wellclear::sim wellclear::feeds wellclear::net wellclear::geo)
