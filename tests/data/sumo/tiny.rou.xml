<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-made vTypes for the interacttraj tests. -->
<routes>
    <vType id="car" length="4.00" width="2.00" vClass="passenger"/>
    <vTypeDistribution id="heavy">
        <vType id="lorry" vClass="truck" probability="1"/>
    </vTypeDistribution>
</routes>
