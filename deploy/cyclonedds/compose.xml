<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration of the containers of deploy/docker-compose.yml
  (the image's default CYCLONEDDS_URI): DDS stays on the compose network.

  - eth0 only, the container's interface on the compose network; no
    multicast, so nothing leaves the compose bridge even when it would route
    multicast: discovery is unicast to the compose service names, which
    Docker's DNS resolves to the containers on this network.
  - A name that does not resolve yet (its container is not running) is
    skipped; discovery is symmetric, so the container that starts later
    finds the earlier ones and they learn its address from it. Cyclone
    says so at start ("add_peer_addresses: monitor: unknown address"):
    harmless.
  - localhost is a peer too, so the healthcheck's and `docker exec`'s
    wellclear-topic find the service in their own container.
  - ParticipantIndex auto: a container holds its service plus a few
    short-lived tools; 20 leaves room and keeps the unicast discovery small
    (peers x indices packets per round).
  - A participant lease of 2 s, like loopback.xml: a stopped container
    disappears from its peers within 2 s.
  Keep the Peers in step with the service names of deploy/docker-compose.yml.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0" multicast="false" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <EnableMulticastLoopback>false</EnableMulticastLoopback>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="localhost" />
        <Peer Address="traffic" />
        <Peer Address="tracker" />
        <Peer Address="monitor" />
        <Peer Address="recorder" />
        <Peer Address="agent1" />
        <Peer Address="agent2" />
        <Peer Address="agent3" />
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
