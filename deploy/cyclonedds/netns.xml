<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration of tests/integration/netns_test.sh and
  netns_sectors_test.sh: three or four "hosts" (network namespaces) on one
  bridge, 10.77.0.1-4 on each one's eth0.
  The test creates the namespaces, the bridge and the veth pairs itself, in
  namespaces of its own: nothing here touches the host's interfaces.

  - eth0 only, no multicast: discovery is unicast to the four addresses,
    the way hosts on a network without multicast find each other; a real
    deployment lists its own hosts here.
  - ParticipantIndex auto, up to 20 participants per host.
  - A participant lease of 2 s (as loopback.xml): a host whose link is down
    for longer disappears from the others, and is found again when the
    link returns (SPDP keeps going to the peers).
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
        <Peer Address="10.77.0.1" />
        <Peer Address="10.77.0.2" />
        <Peer Address="10.77.0.3" />
        <Peer Address="10.77.0.4" />
      </Peers>
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
