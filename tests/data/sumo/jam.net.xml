<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-24T15:13:00.346191+00:00 by Eclipse SUMO netconvert 1.29.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="jam.nod.xml"/>
        <edge-files value="jam.edg.xml"/>
    </input>

    <output>
        <output-file value="jam.net.xml"/>
    </output>

    <tls_building>
        <tls.green.time value="8"/>
        <tls.crossing-min.time value="4"/>
    </tls_building>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <pedestrian>
        <crossings.guess value="true"/>
    </pedestrian>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" walkingareas="true" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="150.00,90.00" convBoundary="0.00,0.00,350.00,180.00" origBoundary="-150.00,-90.00,200.00,90.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" disallow="pedestrian" speed="6.51" length="9.03" shape="148.40,100.40 148.05,97.95 147.00,96.20 145.25,95.15 142.80,94.80"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" disallow="pedestrian" speed="13.89" length="20.80" shape="148.40,100.40 148.40,79.60"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" disallow="pedestrian" speed="8.67" length="5.56" shape="148.40,100.40 148.95,95.15 149.06,94.89"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" disallow="pedestrian" speed="8.67" length="11.29" shape="149.06,94.89 150.60,91.40 153.35,89.15 157.20,88.40"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" disallow="pedestrian" speed="6.51" length="4.75" shape="157.20,94.80 154.75,95.15 153.00,96.20 152.88,96.40"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" disallow="pedestrian" speed="19.45" length="14.40" shape="157.20,94.80 142.80,94.80"/>
        <lane id=":C_4_1" index="1" disallow="pedestrian" speed="19.45" length="14.40" shape="157.20,91.60 142.80,91.60"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" disallow="pedestrian" speed="8.67" length="3.71" shape="157.20,91.60 153.56,90.89"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" disallow="pedestrian" speed="6.51" length="4.28" shape="152.88,96.40 151.95,97.95 151.60,100.40"/>
    </edge>
    <edge id=":C_16" function="internal">
        <lane id=":C_16_0" index="0" disallow="pedestrian" speed="8.67" length="13.14" shape="153.56,90.89 153.35,90.85 150.60,88.60 148.95,84.85 148.40,79.60"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" disallow="pedestrian" speed="6.51" length="4.75" shape="151.60,79.60 151.95,82.05 153.00,83.80 153.20,83.92"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" disallow="pedestrian" speed="13.89" length="20.80" shape="151.60,79.60 151.60,100.40"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" disallow="pedestrian" speed="8.67" length="5.56" shape="151.60,79.60 151.05,84.85 150.94,85.11"/>
    </edge>
    <edge id=":C_17" function="internal">
        <lane id=":C_17_0" index="0" disallow="pedestrian" speed="6.51" length="4.28" shape="153.20,83.92 154.75,84.85 157.20,85.20"/>
    </edge>
    <edge id=":C_18" function="internal">
        <lane id=":C_18_0" index="0" disallow="pedestrian" speed="8.67" length="11.29" shape="150.94,85.11 149.40,88.60 146.65,90.85 142.80,91.60"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" disallow="pedestrian" speed="6.51" length="4.75" shape="142.80,85.20 145.25,84.85 147.00,83.80 147.12,83.60"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" disallow="pedestrian" speed="19.45" length="14.40" shape="142.80,85.20 157.20,85.20"/>
        <lane id=":C_11_1" index="1" disallow="pedestrian" speed="19.45" length="14.40" shape="142.80,88.40 157.20,88.40"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" disallow="pedestrian" speed="8.67" length="3.71" shape="142.80,88.40 146.44,89.11"/>
    </edge>
    <edge id=":C_19" function="internal">
        <lane id=":C_19_0" index="0" disallow="pedestrian" speed="6.51" length="4.28" shape="147.12,83.60 148.05,82.05 148.40,79.60"/>
    </edge>
    <edge id=":C_20" function="internal">
        <lane id=":C_20_0" index="0" disallow="pedestrian" speed="8.67" length="13.14" shape="146.44,89.11 146.65,89.15 149.40,91.40 151.05,95.15 151.60,100.40"/>
    </edge>
    <edge id=":C_c0" function="crossing" crossingEdges="CN NC">
        <lane id=":C_c0_0" index="0" allow="pedestrian" speed="2.78" length="6.40" width="4.00" shape="153.20,98.40 146.80,98.40" outlineShape="153.30,100.40 146.70,100.40 146.80,96.40 157.20,96.40 155.98,96.51 154.98,96.84 154.20,97.40 153.64,98.18 153.31,99.18"/>
    </edge>
    <edge id=":C_c1" function="crossing" crossingEdges="CE EC">
        <lane id=":C_c1_0" index="0" allow="pedestrian" speed="2.78" length="12.80" width="4.00" shape="155.20,83.60 155.20,96.40" outlineShape="157.20,83.50 157.20,96.50 155.98,96.51 154.98,96.84 154.20,97.40 153.64,98.18 153.53,98.51 153.20,96.40 153.20,83.60 153.53,81.49 153.64,81.82 154.20,82.60 154.98,83.16 155.98,83.49"/>
    </edge>
    <edge id=":C_c2" function="crossing" crossingEdges="CS SC">
        <lane id=":C_c2_0" index="0" allow="pedestrian" speed="2.78" length="6.40" width="4.00" shape="146.80,81.60 153.20,81.60" outlineShape="146.70,79.60 153.30,79.60 157.20,83.60 157.20,81.60 155.20,79.60 153.20,79.60 157.20,83.60 146.80,83.60"/>
    </edge>
    <edge id=":C_w0" function="walkingarea">
        <lane id=":C_w0_0" index="0" allow="pedestrian" speed="2.78" length="11.42" width="4.00" shape="146.80,83.60 146.80,79.60 144.80,79.60 142.80,83.60 142.80,86.80 142.80,90.00 142.80,93.20 142.80,96.40 144.80,100.40 146.80,100.40 146.80,96.40"/>
    </edge>
    <edge id=":C_w1" function="walkingarea">
        <lane id=":C_w1_0" index="0" allow="pedestrian" speed="2.78" length="3.30" width="4.00" shape="153.20,100.40 155.20,100.40 157.20,98.40 157.20,96.40 155.98,96.51 154.98,96.84 154.20,97.40 153.64,98.18 153.31,99.18"/>
    </edge>
    <edge id=":C_w2" function="walkingarea">
        <lane id=":C_w2_0" index="0" allow="pedestrian" speed="2.78" length="3.30" width="4.00" shape="157.20,83.60 157.20,81.60 155.20,79.60 153.20,79.60 153.31,80.82 153.64,81.82 154.20,82.60 154.98,83.16 155.98,83.49"/>
    </edge>
    <edge id=":E_0" function="internal">
        <lane id=":E_0_0" index="0" allow="bicycle" speed="5.28" length="6.13" width="1.50" shape="256.05,100.40 255.88,98.32 255.36,96.84 254.50,95.95 253.30,95.65"/>
        <lane id=":E_0_1" index="1" disallow="pedestrian bicycle" speed="6.38" length="8.63" shape="258.40,100.40 258.08,97.95 257.12,96.20 255.53,95.15 253.30,94.80"/>
    </edge>
    <edge id=":E_2" function="internal">
        <lane id=":E_2_0" index="0" disallow="pedestrian bicycle" speed="8.58" length="16.48" shape="258.40,100.40 258.92,95.15 260.47,91.40 263.07,89.15 266.70,88.40"/>
    </edge>
    <edge id=":E_3" function="internal">
        <lane id=":E_3_0" index="0" allow="bicycle" speed="6.51" length="9.04" width="1.50" shape="266.70,92.45 265.50,92.95 264.64,94.44 264.12,96.92 263.95,100.40"/>
        <lane id=":E_3_1" index="1" disallow="pedestrian bicycle" speed="7.22" length="11.37" shape="266.70,91.60 264.47,92.15 262.88,93.80 261.92,96.55 261.60,100.40"/>
    </edge>
    <edge id=":E_5" function="internal">
        <lane id=":E_5_0" index="0" disallow="pedestrian" speed="13.89" length="13.40" shape="266.70,91.60 253.30,91.60"/>
    </edge>
    <edge id=":E_6" function="internal">
        <lane id=":E_6_0" index="0" disallow="pedestrian" speed="13.89" length="13.87" shape="253.30,85.20 257.60,85.70 260.71,86.80 263.47,87.90 266.70,88.40"/>
    </edge>
    <edge id=":E_7" function="internal">
        <lane id=":E_7_0" index="0" allow="bicycle" speed="8.85" length="6.62" width="1.50" shape="253.30,89.25 257.96,89.95 259.58,90.96"/>
        <lane id=":E_7_1" index="1" disallow="pedestrian bicycle" speed="8.58" length="3.50" shape="253.30,88.40 256.73,89.11"/>
    </edge>
    <edge id=":E_9" function="internal">
        <lane id=":E_9_0" index="0" allow="bicycle" speed="8.85" length="10.96" width="1.50" shape="259.58,90.96 261.29,92.04 263.28,95.52 263.95,100.40"/>
        <lane id=":E_9_1" index="1" disallow="pedestrian bicycle" speed="8.58" length="12.98" shape="256.73,89.11 256.93,89.15 259.52,91.40 261.08,95.15 261.60,100.40"/>
    </edge>
    <edge id=":E_c0" function="crossing" crossingEdges="EC CE">
        <lane id=":E_c0_0" index="0" allow="pedestrian" speed="2.78" length="12.80" width="4.00" shape="255.30,96.40 255.30,83.60" outlineShape="253.30,96.50 253.30,83.50 257.30,83.15 253.30,81.60 253.30,83.60 257.30,83.60 257.30,96.40 255.17,98.75 255.08,98.18 254.80,97.40 254.41,96.84 253.91,96.51"/>
    </edge>
    <edge id=":E_w0" function="walkingarea">
        <lane id=":E_w0_0" index="0" allow="pedestrian" speed="2.78" length="10.41" width="4.00" shape="266.70,93.20 266.70,90.00 266.70,86.80 253.30,81.60 253.30,83.60 256.78,84.07 259.63,85.47 261.85,87.80 263.43,91.07 264.38,95.27"/>
    </edge>
    <edge id=":E_w1" function="walkingarea">
        <lane id=":E_w1_0" index="0" allow="pedestrian" speed="2.78" length="2.24" width="4.00" shape="253.30,96.40 253.30,98.40 255.24,99.18 255.08,98.18 254.80,97.40 254.41,96.84 253.91,96.51"/>
    </edge>
    <edge id=":EE_w0" function="walkingarea">
        <lane id=":EE_w0_0" index="0" allow="pedestrian" speed="2.78" length="3.20" width="6.40" shape="350.00,90.00 350.00,93.20 350.00,86.80 350.00,90.00"/>
    </edge>
    <edge id=":N_w0" function="walkingarea">
        <lane id=":N_w0_0" index="0" allow="pedestrian" speed="2.78" length="8.40" width="2.00" shape="146.80,180.00 144.80,180.00 155.20,180.00 153.20,180.00"/>
    </edge>
    <edge id=":S_w0" function="walkingarea">
        <lane id=":S_w0_0" index="0" allow="pedestrian" speed="2.78" length="8.40" width="2.00" shape="153.20,0.00 155.20,0.00 144.80,0.00 146.80,0.00"/>
    </edge>
    <edge id=":W_w0" function="walkingarea">
        <lane id=":W_w0_0" index="0" allow="pedestrian" speed="2.78" length="9.60" width="12.80" shape="0.00,90.00 0.00,83.60 0.00,96.40 0.00,90.00"/>
    </edge>

    <edge id="CE" from="C" to="E" priority="-1">
        <lane id="CE_0" index="0" allow="pedestrian" speed="13.89" length="96.10" width="2.00" shape="157.20,82.60 253.30,82.60"/>
        <lane id="CE_1" index="1" disallow="pedestrian" speed="13.89" length="96.10" shape="157.20,85.20 253.30,85.20"/>
        <lane id="CE_2" index="2" disallow="pedestrian" speed="13.89" length="96.10" shape="157.20,88.40 253.30,88.40"/>
    </edge>
    <edge id="CN" from="C" to="N" priority="-1">
        <lane id="CN_0" index="0" allow="pedestrian" speed="13.89" length="79.60" width="2.00" shape="154.20,100.40 154.20,180.00"/>
        <lane id="CN_1" index="1" disallow="pedestrian" speed="13.89" length="79.60" shape="151.60,100.40 151.60,180.00"/>
    </edge>
    <edge id="CS" from="C" to="S" priority="-1">
        <lane id="CS_0" index="0" allow="pedestrian" speed="13.89" length="79.60" width="2.00" shape="145.80,79.60 145.80,0.00"/>
        <lane id="CS_1" index="1" disallow="pedestrian" speed="13.89" length="79.60" shape="148.40,79.60 148.40,0.00"/>
    </edge>
    <edge id="CW" from="C" to="W" priority="-1">
        <lane id="CW_0" index="0" speed="25.00" length="142.80" shape="142.80,94.80 0.00,94.80"/>
        <lane id="CW_1" index="1" speed="25.00" length="142.80" shape="142.80,91.60 0.00,91.60"/>
    </edge>
    <edge id="EC" from="E" to="C" priority="-1">
        <lane id="EC_0" index="0" allow="pedestrian" speed="13.89" length="96.10" width="2.00" shape="253.30,97.40 157.20,97.40"/>
        <lane id="EC_1" index="1" disallow="pedestrian" speed="13.89" length="96.10" shape="253.30,94.80 157.20,94.80"/>
        <lane id="EC_2" index="2" disallow="pedestrian" speed="13.89" length="96.10" shape="253.30,91.60 157.20,91.60"/>
    </edge>
    <edge id="EEE" from="E" to="EE" priority="-1">
        <lane id="EEE_0" index="0" speed="13.89" length="83.30" shape="266.70,88.40 350.00,88.40"/>
    </edge>
    <edge id="EEEr" from="EE" to="E" priority="-1">
        <lane id="EEEr_0" index="0" speed="13.89" length="83.30" shape="350.00,91.60 266.70,91.60"/>
    </edge>
    <edge id="EEN" from="E" to="EN" priority="-1">
        <lane id="EEN_0" index="0" allow="bicycle" speed="8.33" length="69.60" width="1.50" shape="263.95,100.40 263.95,170.00"/>
        <lane id="EEN_1" index="1" disallow="pedestrian bicycle" speed="8.33" length="69.60" shape="261.60,100.40 261.60,170.00"/>
    </edge>
    <edge id="ENE" from="EN" to="E" priority="-1">
        <lane id="ENE_0" index="0" allow="bicycle" speed="8.33" length="69.60" width="1.50" shape="256.05,170.00 256.05,100.40"/>
        <lane id="ENE_1" index="1" disallow="pedestrian bicycle" speed="8.33" length="69.60" shape="258.40,170.00 258.40,100.40"/>
    </edge>
    <edge id="NC" from="N" to="C" priority="-1">
        <lane id="NC_0" index="0" allow="pedestrian" speed="13.89" length="79.60" width="2.00" shape="145.80,180.00 145.80,100.40"/>
        <lane id="NC_1" index="1" disallow="pedestrian" speed="13.89" length="79.60" shape="148.40,180.00 148.40,100.40"/>
    </edge>
    <edge id="SC" from="S" to="C" priority="-1">
        <lane id="SC_0" index="0" allow="pedestrian" speed="13.89" length="79.60" width="2.00" shape="154.20,0.00 154.20,79.60"/>
        <lane id="SC_1" index="1" disallow="pedestrian" speed="13.89" length="79.60" shape="151.60,0.00 151.60,79.60"/>
    </edge>
    <edge id="WC" from="W" to="C" priority="-1">
        <lane id="WC_0" index="0" speed="25.00" length="142.80" shape="0.00,85.20 142.80,85.20"/>
        <lane id="WC_1" index="1" speed="25.00" length="142.80" shape="0.00,88.40 142.80,88.40"/>
    </edge>

    <tlLogic id="C" type="static" programID="0" offset="0">
        <phase duration="8"  state="rrrGGGgrrrGGGgrrr"/>
        <phase duration="5"  state="rrryyyyrrryyyyrrr"/>
        <phase duration="8"  state="GGgrrrrGGgrrrrrrr"/>
        <phase duration="5"  state="yyyrrrryyyrrrrrrr"/>
        <phase duration="5"  state="rrrrrrrrrrrrrrGGG"/>
        <phase duration="5"  state="rrrrrrrrrrrrrrrrr"/>
    </tlLogic>

    <junction id="C" type="traffic_light" x="150.00" y="90.00" incLanes="NC_0 NC_1 EC_0 EC_1 EC_2 SC_0 SC_1 WC_0 WC_1 :C_w1_0 :C_w2_0 :C_w0_0" intLanes=":C_0_0 :C_1_0 :C_14_0 :C_15_0 :C_4_0 :C_4_1 :C_16_0 :C_17_0 :C_8_0 :C_18_0 :C_19_0 :C_11_0 :C_11_1 :C_20_0 :C_c0_0 :C_c1_0 :C_c2_0" shape="144.80,100.40 155.20,100.40 155.42,99.29 155.70,98.90 156.09,98.62 156.59,98.46 157.20,98.40 157.20,81.60 156.09,81.38 155.70,81.10 155.42,80.71 155.26,80.21 155.20,79.60 144.80,79.60 144.58,81.82 144.30,82.60 143.91,83.16 143.41,83.49 142.80,83.60 142.80,96.40 143.91,96.84 144.30,97.40 144.58,98.18 144.74,99.18">
        <request index="0"  response="00100000000110000" foes="00100000000110000" cont="0"/>
        <request index="1"  response="10111110001110000" foes="10111111001110000" cont="0"/>
        <request index="2"  response="01111100101110000" foes="01111100101110000" cont="1"/>
        <request index="3"  response="01100000000000000" foes="01110000100000000" cont="1"/>
        <request index="4"  response="01000000000000100" foes="01010001100000111" cont="0"/>
        <request index="5"  response="01000001000000100" foes="01010001100000111" cont="0"/>
        <request index="6"  response="11001111000000100" foes="11001111100000110" cont="1"/>
        <request index="7"  response="11001100000000000" foes="11001100000000000" cont="1"/>
        <request index="8"  response="10111100001111000" foes="10111100001111100" cont="0"/>
        <request index="9"  response="10011100001110010" foes="10011100001110010" cont="1"/>
        <request index="10" response="10000000000000000" foes="10000000001000010" cont="1"/>
        <request index="11" response="01000001010000000" foes="01000001111000110" cont="0"/>
        <request index="12" response="01000001000000100" foes="01000001111000110" cont="0"/>
        <request index="13" response="00100001000111100" foes="00100001100111110" cont="1"/>
        <request index="14" response="00000000000000000" foes="00010000100001111" cont="0"/>
        <request index="15" response="00000000000000000" foes="00001100011111100" cont="0"/>
        <request index="16" response="00000000000000000" foes="00000011111000010" cont="0"/>
    </junction>
    <junction id="E" type="priority" x="260.00" y="90.00" incLanes="ENE_0 ENE_1 EEEr_0 CE_0 CE_1 CE_2 :E_w1_0" intLanes=":E_0_0 :E_0_1 :E_2_0 :E_3_0 :E_3_1 :E_5_0 :E_6_0 :E_9_0 :E_9_1 :E_c0_0" shape="255.30,100.40 264.70,100.40 264.76,98.20 264.92,96.40 265.20,95.00 265.59,94.00 266.09,93.40 266.70,93.20 266.70,86.80 263.71,86.41 261.63,85.45 258.37,82.95 256.29,81.99 253.30,81.60 253.30,98.40 254.41,98.62 254.80,98.90 255.08,99.29 255.24,99.79">
        <request index="0" response="1000000000" foes="1000000010" cont="0"/>
        <request index="1" response="1000000001" foes="1000000001" cont="0"/>
        <request index="2" response="0111100000" foes="0111100000" cont="0"/>
        <request index="3" response="0000000000" foes="0010000000" cont="0"/>
        <request index="4" response="0000000000" foes="0110000000" cont="0"/>
        <request index="5" response="0000000000" foes="1110000100" cont="0"/>
        <request index="6" response="0000000000" foes="1000000100" cont="0"/>
        <request index="7" response="0000111000" foes="1000111100" cont="1"/>
        <request index="8" response="0000110000" foes="1000110100" cont="1"/>
        <request index="9" response="0111100000" foes="0111100011" cont="0"/>
    </junction>
    <junction id="EE" type="dead_end" x="350.00" y="90.00" incLanes="EEE_0" intLanes="" shape="350.00,90.00 350.00,86.80 350.00,90.00"/>
    <junction id="EN" type="dead_end" x="260.00" y="170.00" incLanes="EEN_0 EEN_1" intLanes="" shape="260.00,170.00 264.70,170.00 260.00,170.00"/>
    <junction id="N" type="dead_end" x="150.00" y="180.00" incLanes="CN_0 CN_1" intLanes="" shape="150.00,180.00 155.20,180.00 150.00,180.00"/>
    <junction id="S" type="dead_end" x="150.00" y="0.00" incLanes="CS_0 CS_1" intLanes="" shape="150.00,0.00 144.80,0.00 150.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="90.00" incLanes="CW_0 CW_1" intLanes="" shape="0.00,90.00 0.00,96.40 0.00,90.00"/>

    <junction id=":C_14_0" type="internal" x="149.06" y="94.89" incLanes=":C_2_0 SC_1" intLanes=":C_4_0 :C_4_1 :C_6_0 :C_7_0 :C_8_0 :C_11_0 :C_11_1 :C_13_0 :C_c0_0 :C_c1_0"/>
    <junction id=":C_15_0" type="internal" x="152.88" y="96.40" incLanes=":C_3_0" intLanes=":C_8_0 :C_13_0 :C_c0_0 :C_c1_0"/>
    <junction id=":C_16_0" type="internal" x="153.56" y="90.89" incLanes=":C_6_0 WC_0 WC_1" intLanes=":C_1_0 :C_2_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1 :C_c1_0 :C_c2_0"/>
    <junction id=":C_17_0" type="internal" x="153.20" y="83.92" incLanes=":C_7_0" intLanes=":C_2_0 :C_11_0 :C_11_1 :C_c1_0 :C_c2_0"/>
    <junction id=":C_18_0" type="internal" x="150.94" y="85.11" incLanes=":C_9_0 NC_1" intLanes=":C_0_0 :C_1_0 :C_4_0 :C_4_1 :C_6_0 :C_11_0 :C_11_1 :C_13_0 :C_c2_0"/>
    <junction id=":C_19_0" type="internal" x="147.12" y="83.60" incLanes=":C_10_0" intLanes=":C_1_0 :C_6_0 :C_c2_0"/>
    <junction id=":C_20_0" type="internal" x="146.44" y="89.11" incLanes=":C_13_0 EC_1 EC_2" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_8_0 :C_9_0 :C_c0_0"/>
    <junction id=":E_9_0" type="internal" x="259.58" y="90.96" incLanes=":E_7_0 EEEr_0" intLanes=":E_2_0 :E_3_0 :E_3_1 :E_5_0 :E_c0_0"/>
    <junction id=":E_9_1" type="internal" x="256.73" y="89.11" incLanes=":E_7_1 EEEr_0" intLanes=":E_2_0 :E_3_0 :E_3_1 :E_5_0 :E_c0_0"/>

    <connection from="CE" to="EEE" fromLane="1" toLane="0" via=":E_6_0" dir="s" state="M"/>
    <connection from="CE" to="EEN" fromLane="2" toLane="0" via=":E_7_0" dir="l" state="m"/>
    <connection from="CE" to="EEN" fromLane="2" toLane="1" via=":E_7_1" dir="l" state="m"/>
    <connection from="EC" to="CN" fromLane="1" toLane="1" via=":C_3_0" tl="C" linkIndex="3" dir="r" state="o"/>
    <connection from="EC" to="CW" fromLane="1" toLane="0" via=":C_4_0" tl="C" linkIndex="4" dir="s" state="o"/>
    <connection from="EC" to="CW" fromLane="2" toLane="1" via=":C_4_1" tl="C" linkIndex="5" dir="s" state="o"/>
    <connection from="EC" to="CS" fromLane="2" toLane="1" via=":C_6_0" tl="C" linkIndex="6" dir="l" state="o"/>
    <connection from="EEEr" to="EEN" fromLane="0" toLane="0" via=":E_3_0" dir="r" state="M"/>
    <connection from="EEEr" to="EEN" fromLane="0" toLane="1" via=":E_3_1" dir="r" state="M"/>
    <connection from="EEEr" to="EC" fromLane="0" toLane="2" via=":E_5_0" dir="s" state="M"/>
    <connection from="ENE" to="EC" fromLane="0" toLane="1" via=":E_0_0" dir="r" state="m"/>
    <connection from="ENE" to="EC" fromLane="1" toLane="1" via=":E_0_1" dir="r" state="m"/>
    <connection from="ENE" to="EEE" fromLane="1" toLane="0" via=":E_2_0" dir="l" state="m"/>
    <connection from="NC" to="CW" fromLane="1" toLane="0" via=":C_0_0" tl="C" linkIndex="0" dir="r" state="o"/>
    <connection from="NC" to="CS" fromLane="1" toLane="1" via=":C_1_0" tl="C" linkIndex="1" dir="s" state="o"/>
    <connection from="NC" to="CE" fromLane="1" toLane="2" via=":C_2_0" tl="C" linkIndex="2" dir="l" state="o"/>
    <connection from="SC" to="CE" fromLane="1" toLane="1" via=":C_7_0" tl="C" linkIndex="7" dir="r" state="o"/>
    <connection from="SC" to="CN" fromLane="1" toLane="1" via=":C_8_0" tl="C" linkIndex="8" dir="s" state="o"/>
    <connection from="SC" to="CW" fromLane="1" toLane="1" via=":C_9_0" tl="C" linkIndex="9" dir="l" state="o"/>
    <connection from="WC" to="CS" fromLane="0" toLane="1" via=":C_10_0" tl="C" linkIndex="10" dir="r" state="o"/>
    <connection from="WC" to="CE" fromLane="0" toLane="1" via=":C_11_0" tl="C" linkIndex="11" dir="s" state="o"/>
    <connection from="WC" to="CE" fromLane="1" toLane="2" via=":C_11_1" tl="C" linkIndex="12" dir="s" state="o"/>
    <connection from="WC" to="CN" fromLane="1" toLane="1" via=":C_13_0" tl="C" linkIndex="13" dir="l" state="o"/>

    <connection from=":C_0" to="CW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="CS" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_2" to="CE" fromLane="0" toLane="2" via=":C_14_0" dir="l" state="m"/>
    <connection from=":C_14" to="CE" fromLane="0" toLane="2" dir="l" state="m"/>
    <connection from=":C_3" to="CN" fromLane="0" toLane="1" via=":C_15_0" dir="r" state="m"/>
    <connection from=":C_15" to="CN" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from=":C_4" to="CW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_4" to="CW" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_6" to="CS" fromLane="0" toLane="1" via=":C_16_0" dir="l" state="m"/>
    <connection from=":C_16" to="CS" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from=":C_7" to="CE" fromLane="0" toLane="1" via=":C_17_0" dir="r" state="m"/>
    <connection from=":C_17" to="CE" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from=":C_8" to="CN" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_9" to="CW" fromLane="0" toLane="1" via=":C_18_0" dir="l" state="m"/>
    <connection from=":C_18" to="CW" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_10" to="CS" fromLane="0" toLane="1" via=":C_19_0" dir="r" state="m"/>
    <connection from=":C_19" to="CS" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from=":C_11" to="CE" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":C_11" to="CE" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":C_13" to="CN" fromLane="0" toLane="1" via=":C_20_0" dir="l" state="m"/>
    <connection from=":C_20" to="CN" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from=":E_0" to="EC" fromLane="0" toLane="1" dir="r" state="M"/>
    <connection from=":E_0" to="EC" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from=":E_2" to="EEE" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":E_3" to="EEN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":E_3" to="EEN" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from=":E_5" to="EC" fromLane="0" toLane="2" dir="s" state="M"/>
    <connection from=":E_6" to="EEE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E_7" to="EEN" fromLane="0" toLane="0" via=":E_9_0" dir="l" state="m"/>
    <connection from=":E_9" to="EEN" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":E_7" to="EEN" fromLane="1" toLane="1" via=":E_9_1" dir="l" state="m"/>
    <connection from=":E_9" to="EEN" fromLane="1" toLane="1" dir="l" state="M"/>

    <connection from=":C_c0" to=":C_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_c1" to=":C_w1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_c2" to=":C_w2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w0" to=":C_c2" fromLane="0" toLane="0" tl="C" linkIndex="16" dir="s" state="M"/>
    <connection from=":C_w0" to="CS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w0" to="CW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="WC" to=":C_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="NC" to=":C_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w1" to=":C_c0" fromLane="0" toLane="0" tl="C" linkIndex="14" dir="s" state="M"/>
    <connection from=":C_w1" to="CN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="EC" to=":C_w1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_w2" to=":C_c1" fromLane="0" toLane="0" tl="C" linkIndex="15" dir="s" state="M"/>
    <connection from=":C_w2" to="CE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="SC" to=":C_w2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E_c0" to=":E_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E_w0" to="EEE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="EEEr" to=":E_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="CE" to=":E_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":E_w1" to=":E_c0" fromLane="0" toLane="0" dir="s" state="m"/>
    <connection from=":E_w1" to="EC" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":EE_w0" to="EEEr" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="EEE" to=":EE_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":N_w0" to="NC" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="CN" to=":N_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":S_w0" to="SC" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="CS" to=":S_w0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":W_w0" to="WC" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="CW" to=":W_w0" fromLane="0" toLane="0" dir="s" state="M"/>
</net>
