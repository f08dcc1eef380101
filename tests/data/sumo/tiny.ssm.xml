<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-made SSM output for tiny.fcd.xml: turner (CROSSING_LEADER, type 10) passes the
     conflict point before car1; both vehicles report the conflict (the mirror has type 11). -->
<SSMLog>
    <conflict begin="0.00" end="0.50" ego="turner" foe="car1">
        <minTTC time="0.20" position="101.00,-6.00" type="10" value="1.50"/>
        <maxDRAC time="0.10" position="101.00,-6.00" type="10" value="2.10"/>
        <PET time="0.40" position="101.00,-6.00" type="17" value="0.80"/>
    </conflict>
    <conflict begin="0.00" end="0.50" ego="car1" foe="turner">
        <minTTC time="0.20" position="101.00,-6.00" type="11" value="1.50"/>
        <maxDRAC time="0.10" position="101.00,-6.00" type="11" value="2.10"/>
        <PET time="0.40" position="101.00,-6.00" type="17" value="0.80"/>
    </conflict>
    <conflict begin="0.10" end="0.50" ego="car1" foe="car0">
        <minTTC time="NA" position="NA" type="NA" value="NA"/>
        <maxDRAC time="0.30" position="44.00,-4.80" type="2" value="3.50"/>
        <PET time="NA" position="NA" type="NA" value="NA"/>
    </conflict>
</SSMLog>
