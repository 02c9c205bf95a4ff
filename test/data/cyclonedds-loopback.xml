<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only (tests, benchmarks, CI): interface lo, no multicast, unicast
     discovery to 127.0.0.1 (participant indexes 0..29 on each domain). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>29</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
