<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10 configuration for a client that talks to semmap on THIS machine only (the
  interoperability test's semmap_cyclone_client; a fleet manager on Cyclone can start from it).
  It mirrors semmap's Fast DDS profile semmap_local (config/dds/semmap_profiles.xml):

  - UDPv4 on 127.0.0.1 only, no multicast at all (AllowMulticast false): nothing leaves the machine.
  - Unicast discovery to 127.0.0.1. Both sides use the RTPS default port mapping (base 7400, domain
    gain 250, participant gain 2, discovery unicast offset 10, user unicast 11), so participant
    index i of domain d listens for discovery on 7410 + 250 d + 2 i.
  - ParticipantIndex auto: Cyclone takes the lowest free index, after the Fast DDS participants
    already running. semmap's participants send their announcements to indices 0..63
    (maxInitialPeersRange 64), so up to 63 semmap processes can run before this client and it is
    still found; MaxAutoParticipantIndex 63 makes this client announce itself to the same range,
    so it also finds semmap processes started after it.
  - No shared memory (semmap's Fast DDS SHM transport is Fast DDS-only; the two meet on UDP).
  Warnings (e.g. a sample that does not deserialise: an IDL mismatch) go to stderr.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
