<additional>
    <!-- Writes traffic light C's state string to tls.xml at every switch. -->
    <timedEvent type="SaveTLSSwitchStates" source="C" dest="tls.xml"/>
</additional>
