# wellclear in containers: traffic (simulated obstacles and radar), tracker,
# the conflict monitor with its dashboard, a recorder, and one container per
# vehicle agent, DDS over this project's own network with
# deploy/cyclonedds/compose.xml. Configuration is mounted read-only from
# deploy/configs, deploy/scenarios and deploy/cyclonedds.
#
#   tests/docker/base-image.sh                       # once: debian:bookworm-slim
#   docker-compose -f deploy/docker-compose.yml up --build -d
#   docker-compose -f deploy/docker-compose.yml ps   # every service "healthy"
#   docker-compose -f deploy/docker-compose.yml down -v
#
# `docker compose` (v2) reads the same file. The services' names are the DDS
# peers of compose.xml: keep both lists in step.
version: "2.4"

x-wellclear: &wellclear
  image: ${WELLCLEAR_IMAGE:-wellclear:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  init: true
  restart: unless-stopped
  environment:
    CYCLONEDDS_URI: file:///etc/wellclear/cyclonedds/compose.xml
  volumes:
    - ./configs:/etc/wellclear/configs:ro
    - ./scenarios:/etc/wellclear/scenarios:ro
    - ./cyclonedds:/etc/wellclear/cyclonedds:ro
  networks: [dds]

# Healthy = the service's own ServiceStatus is on the bus (docker/healthcheck.sh).
x-health: &health
  interval: 5s
  timeout: 10s
  retries: 3
  start_period: 20s

services:
  tracker:
    <<: *wellclear
    command: [tracker, --config, /etc/wellclear/configs/tracker.textproto]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, tracker]

  # The dashboard: http://127.0.0.1:8080/ on the host (127.0.0.1 only; set
  # WELLCLEAR_DASHBOARD_PORT for another host port, to empty for any free one). Inside the container it
  # listens on 0.0.0.0 (docker/monitor.compose.textproto, in the image) for
  # Docker to forward to it.
  monitor:
    <<: *wellclear
    command: [monitor, --config, /etc/wellclear/compose/monitor.textproto]
    ports:
      - "127.0.0.1:${WELLCLEAR_DASHBOARD_PORT-8080}:8080"
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, monitor, --http, "8080"]

  # Every topic into the named volume "recordings" (`down` keeps it, `down -v`
  # removes it); read it with
  #   docker-compose -f deploy/docker-compose.yml exec recorder \
  #     wellclear-replay --print /var/lib/wellclear/recordings/compose.wclog
  # A restarted recorder starts the file again.
  recorder:
    <<: *wellclear
    command: [record, --out, /var/lib/wellclear/recordings/compose.wclog]
    volumes:
      - ./cyclonedds:/etc/wellclear/cyclonedds:ro
      - recordings:/var/lib/wellclear/recordings
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, "recorder-[0-9]+"]

  # The obstacles and the radar start with the vehicles, once the tracker,
  # the monitor and the recorder are up.
  traffic:
    <<: *wellclear
    command: [traffic, --config, /etc/wellclear/configs/traffic.textproto]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, traffic]
    depends_on: &after_surveillance
      tracker: { condition: service_healthy }
      monitor: { condition: service_healthy }
      recorder: { condition: service_healthy }

  # Three vehicles beside the obstacle of the shipped traffic scenario
  # (paper_converging: radius 10 m, from (0, 30) south at 5 m/s), on
  # parallel routes that keep at least 30 m from it whatever the start order:
  # the deployment, not the avoidance margin, is what this file shows (the
  # paper's encounter over radar tracks is deploy/demo.sh's business).
  agent1:
    <<: *wellclear
    command: [agent, --config, /etc/wellclear/configs/agent.textproto,
              --id, uav1, --start, "-30,60", --route, "30,60"]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, uav1]
    depends_on: *after_surveillance

  agent2:
    <<: *wellclear
    command: [agent, --config, /etc/wellclear/configs/agent.textproto,
              --id, uav2, --start, "-30,-40", --route, "30,-40"]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, uav2]
    depends_on: *after_surveillance

  agent3:
    <<: *wellclear
    command: [agent, --config, /etc/wellclear/configs/agent.textproto,
              --id, uav3, --start, "-30,-100", --route, "30,-100"]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, uav3]
    depends_on: *after_surveillance

networks:
  dds: {}

volumes:
  recordings: {}
