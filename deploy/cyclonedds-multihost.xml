<?xml version="1.0" encoding="UTF-8"?>
<!--
  Quell across hosts: the Cyclone DDS configuration for components on different machines
  (or, with --deployment netns, different network namespaces of one machine). Every Quell
  process takes it from CYCLONEDDS_URI=file:///path/to/cyclonedds-multihost.xml.

  - QUELL_DDS_INTERFACE names the network interface that joins the hosts (default quell0,
    the netns deployment's veth). On real hosts: export QUELL_DDS_INTERFACE=eth0 (or the
    cell network's interface) on each host.
  - Discovery is multicast (SPDP) on that interface only; data is unicast. A network that
    drops multicast needs the hosts listed instead: AllowMulticast false and one
    <Peer Address="..."/> per host under Discovery/Peers.
  - Lease and linger as on loopback (cyclonedds-loopback.xml): a dead peer is named within
    the stall timeout; a failing process does not wait a second for acknowledgements.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${QUELL_DDS_INTERFACE:-quell0}"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
    <Internal>
      <WriterLingerDuration>200ms</WriterLingerDuration>
    </Internal>
  </Domain>
</CycloneDDS>
