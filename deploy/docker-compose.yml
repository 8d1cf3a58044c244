# wellclear in containers: traffic (simulated obstacles and radar), tracker,
# and one container per vehicle agent, DDS over this project's own network
# with deploy/cyclonedds/compose.xml. Configuration is mounted read-only from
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

  # The obstacles and the radar start with the vehicles, once the tracker is up.
  traffic:
    <<: *wellclear
    command: [traffic, --config, /etc/wellclear/configs/traffic.textproto]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, traffic]
    depends_on:
      tracker: { condition: service_healthy }

  # The vehicles of the shipped traffic scenario (paper_converging): uav1
  # meets its obstacle; uav2 and uav3 fly parallel routes 40 m south and north.
  agent1:
    <<: *wellclear
    command: [agent, --config, /etc/wellclear/configs/agent.textproto,
              --id, uav1, --start, "-30,0", --route, "30,0"]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, uav1]
    depends_on: &agent_deps
      tracker: { condition: service_healthy }

  agent2:
    <<: *wellclear
    command: [agent, --config, /etc/wellclear/configs/agent.textproto,
              --id, uav2, --start, "-30,-40", --route, "30,-40"]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, uav2]
    depends_on: *agent_deps

  agent3:
    <<: *wellclear
    command: [agent, --config, /etc/wellclear/configs/agent.textproto,
              --id, uav3, --start, "-30,40", --route, "30,40"]
    healthcheck:
      <<: *health
      test: [CMD, wellclear-healthcheck, uav3]
    depends_on: *agent_deps

networks:
  dds: {}
