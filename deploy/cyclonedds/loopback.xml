<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration for every wellclear participant in tests,
  scripts and the local demo (DESIGN.md §3, network rule): traffic stays on
  the loopback interface and goes only to 127.0.0.1.

    export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml

  - lo only, no multicast at all: discovery is unicast to the peer 127.0.0.1,
    on the well-known ports of participant indices 0..MaxAutoParticipantIndex.
  - ParticipantIndex auto picks a free index per process; the default maximum
    (9) would cap a host at 10 processes, 120 leaves room for large demos.
  - A participant lease of 2 s makes a crashed process disappear from its
    peers (and its instances become NOT_ALIVE) within 2 s instead of 10 s.
  - Writer heartbeats every 300 ms instead of Cyclone's 100 ms. Without
    multicast a reliable writer sends each heartbeat to each matched reader
    on its own and each is answered; while many processes discover each
    other, the discovery writers of all of them hold data not yet
    acknowledged, and on a loaded host the answers lag, so faster heartbeats
    only bring more heartbeats, acknowledgements and repeated
    retransmissions. 40 agents with tracker, monitor and traffic were all
    matched 2.6-2.9 s after the last start at 300 ms and 1 s, 3.3-4.9 s at
    100 ms, 8-11 s at 20 ms (tests/perf/many_agents.sh, 3 runs each; see
    docs/latency.md). A lost reliable sample would wait up to 300 ms for
    its repair; loopback loses none, but on a network that does keep
    Cyclone's 100 ms (loopback-lossy.xml, netns.xml, compose.xml).
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="false" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <EnableMulticastLoopback>false</EnableMulticastLoopback>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1" />
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <Internal>
      <HeartbeatInterval>300 ms</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
