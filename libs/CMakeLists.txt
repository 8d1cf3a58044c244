# Dependency direction (DESIGN.md §5): services -> service/bus/config/record/web ->
# monitor/tracking/sim/feeds/geo -> avoidance -> core.
add_subdirectory(core)
add_subdirectory(avoidance)
add_subdirectory(sim)
add_subdirectory(geo)
add_subdirectory(feeds)
add_subdirectory(tracking)
add_subdirectory(monitor)
add_subdirectory(config)
add_subdirectory(bus)
add_subdirectory(record)
add_subdirectory(service)
add_subdirectory(web)
