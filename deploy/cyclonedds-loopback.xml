<?xml version="1.0" encoding="UTF-8"?>
<!--
  Quell's default Cyclone DDS configuration: loopback only. Every Quell process uses it
  unless CYCLONEDDS_URI names another configuration (it is compiled into the DDS layer, so
  this holds without the environment variable too). Nothing is sent to any interface but lo.

  - lo has no multicast: discovery is unicast to 127.0.0.1, with automatic participant
    indices up to MaxAutoParticipantIndex (each process takes one; 8 robots x 5 processes and
    a few tools must fit).
  - QUELL_DDS_TAG isolates parallel runs (tests) on one domain.
  - A killed peer's participant is dropped after LeaseDuration; its writers lose liveliness
    sooner, after their own lease (components/dds/include/quell/dds/qos.hpp).
  - A deleted writer waits at most WriterLingerDuration for acknowledgements: peers on
    loopback ack in well under a millisecond, and a dead peer never does, so a process that
    fails because a peer died does not hang on to it for the default second.
-->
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
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
      <Tag>${QUELL_DDS_TAG:-quell}</Tag>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Internal>
      <WriterLingerDuration>200ms</WriterLingerDuration>
    </Internal>
  </Domain>
</CycloneDDS>
