<?xml version="1.0" encoding="UTF-8"?>
<!--
  semmap's DDS profiles (Fast DDS 2.9). This file is compiled into the binaries as the default; a
  launcher config may name another file (dds.profiles_file) that defines the same profile names.

  Participant profiles:
    semmap_local          DEFAULT. Nothing leaves this machine: shared memory (16 MiB segment, so a
                          1 MiB cloud is one message) plus UDPv4 bound to 127.0.0.1; discovery by
                          unicast to 127.0.0.1 only. Fast DDS carries data between processes of
                          one host over shared memory when both ends have it.
    semmap_udp_loopback   UDPv4 on 127.0.0.1 only, no shared memory (benchmarks, diagnosis).
    semmap_network        OPT-IN, for real deployments across hosts: UDPv4 on the host's
                          interfaces, unicast discovery to the peers the launcher config lists
                          (dds.peers), shared memory between processes on one host. See docs/dds.md.

  Endpoint profiles (the same names for data_writer and data_reader):
    stream    RELIABLE, VOLATILE, KEEP_LAST 10: sensor and odometry streams; a slow reader loses
              the oldest samples instead of stalling the writer.
    lossless  RELIABLE, VOLATILE, KEEP_ALL (bounded at 32 samples per robot): every sample arrives,
              in order; the writer blocks (up to 10 s) while a reader catches up.
    map       RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1: map-like state (maps, trajectories, status);
              a reader that joins late gets the latest sample of every robot at once.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>semmap_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <port_queue_capacity>512</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>semmap_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- Discovery announcements go to the ports of this many participants per host. -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>semmap_udp_network</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="semmap_local">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>semmap_shm</transport_id>
          <transport_id>semmap_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="semmap_udp_loopback">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>semmap_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>

    <!-- The launcher adds dds.peers to initialPeersList and, with dds.interfaces, restricts
         the UDP transport to those addresses. -->
    <participant profile_name="semmap_network">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>semmap_shm</transport_id>
          <transport_id>semmap_udp_network</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="stream">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="stream">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="lossless">
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>10</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <!-- Up to 32 unacknowledged samples per robot, 8 robots per writer. -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>8</max_instances><max_samples_per_instance>32</max_samples_per_instance><allocated_samples>8</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="lossless">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <!-- Up to 32 unread samples per robot, 32 robots per reader. -->
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>32</max_instances><max_samples_per_instance>32</max_samples_per_instance><allocated_samples>8</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="map">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="map">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
