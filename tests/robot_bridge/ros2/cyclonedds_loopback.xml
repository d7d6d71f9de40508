<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only, for the tests: no multicast, unicast discovery of the
     participants on 127.0.0.1 (ParticipantIndex auto: without multicast a peer is found at its
     index's port). Each test picks its own domain (ROS_DOMAIN_ID), so parallel tests don't
     cross. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
