<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback only: no multicast, unicast discovery on 127.0.0.1. Without
     ParticipantIndex auto, AllowMulticast false leaves the participants unable to
     find each other. The watermarks and socket buffer fit multi-megabyte models. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <Watermarks>
        <WhcHigh>16MB</WhcHigh>
      </Watermarks>
      <SocketReceiveBufferSize min="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
