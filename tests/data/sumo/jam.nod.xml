<nodes>
    <node id="W" x="-150" y="0"/>
    <node id="C" x="0" y="0" type="traffic_light"/>
    <node id="N" x="0" y="90"/>
    <node id="S" x="0" y="-90"/>
    <node id="E" x="110" y="0" type="priority"/>
    <node id="EN" x="110" y="80"/>
    <node id="EE" x="200" y="0"/>
</nodes>
