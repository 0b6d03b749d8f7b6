<edges>
    <edge id="WC" from="W" to="C" numLanes="2" speed="25"/>
    <edge id="CW" from="C" to="W" numLanes="2" speed="25"/>
    <edge id="NC" from="N" to="C" numLanes="1" speed="13.89" sidewalkWidth="2"/>
    <edge id="CN" from="C" to="N" numLanes="1" speed="13.89" sidewalkWidth="2"/>
    <edge id="SC" from="S" to="C" numLanes="1" speed="13.89" sidewalkWidth="2"/>
    <edge id="CS" from="C" to="S" numLanes="1" speed="13.89" sidewalkWidth="2"/>
    <edge id="CE" from="C" to="E" numLanes="2" speed="13.89" sidewalkWidth="2"/>
    <edge id="EC" from="E" to="C" numLanes="2" speed="13.89" sidewalkWidth="2"/>
    <edge id="EEN" from="E" to="EN" numLanes="1" speed="8.33" bikeLaneWidth="1.5"/>
    <edge id="ENE" from="EN" to="E" numLanes="1" speed="8.33" bikeLaneWidth="1.5"/>
    <edge id="EEE" from="E" to="EE" numLanes="1" speed="13.89"/>
    <edge id="EEEr" from="EE" to="E" numLanes="1" speed="13.89"/>
</edges>
