<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS on loopback only, for the tests (FASTRTPS_DEFAULT_PROFILES_FILE; the Cyclone DDS
     side is cyclonedds_loopback.xml): one UDPv4 transport bound to 127.0.0.1 in place of the
     built-in ones (UDPv4 on every interface, shared memory), unicast discovery on 127.0.0.1, and
     127.0.0.1 as the initial peer, so participants are found at their ports without multicast.
     With Fast DDS's defaults a loopback-only host discovers nothing, and any other host sends on
     every interface. The profile is the default one (is_default_profile), but Fast DDS reads
     this file lazily: load_profiles() before get_default_participant_qos(), or the QoS is the
     built-in default. Each test picks its own domain (ROS_DOMAIN_ID). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="loopback" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>udp_loopback</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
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
</profiles>
