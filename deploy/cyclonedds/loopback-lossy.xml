<?xml version="1.0" encoding="UTF-8" ?>
<!--
  loopback.xml with packet loss injected (issue 10, tests/faults): every
  participant drops 20 % of the UDP packets it sends, discovery, data,
  heartbeats and acknowledgements alike. Internal/Test/XmitLossiness is in
  packets per thousand sent (Cyclone 0.10: "the fraction of outgoing packets
  to drop, specified as samples per thousand"). For tests and rehearsals
  only; the rest is loopback.xml:

    export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback-lossy.xml

  - lo only, no multicast at all: discovery is unicast to the peer 127.0.0.1,
    on the well-known ports of participant indices 0..MaxAutoParticipantIndex.
  - ParticipantIndex auto picks a free index per process; the default maximum
    (9) would cap a host at 10 processes, 120 leaves room for large demos.
  - A participant lease of 2 s makes a crashed process disappear from its
    peers (and its instances become NOT_ALIVE) within 2 s instead of 10 s.
  - Writer heartbeats at Cyclone's 100 ms, not loopback.xml's 300 ms: a
    lost sample is repaired after the next heartbeat, and on a keep-last-1
    topic a later sample of the same instance replaces one not yet
    repaired. With 300 ms this test lost an alert's BEGIN that its END
    followed within the repair time (faults_lossy_test). Where packets are
    lost, repair matters more than discovery time.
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
      <Test>
        <XmitLossiness>200</XmitLossiness>
      </Test>
    </Internal>
  </Domain>
</CycloneDDS>
