<?xml version="1.0" encoding="UTF-8"?>
<config>
  <signingspace nearbelly="0.3" torsositesize="0.077"/>
  <avatargeometry thumbratio="1.197" forearmthickness="0.063" upperarmthickness="0.075" wristsize="0.033">
    <fingergeometry>
      <onefingergeometry digit="1" side="left" tipratio="0.779"/>
      <onefingergeometry digit="2" side="left" tipratio="1.176"/>
      <onefingergeometry digit="3" side="left" tipratio="0.976"/>
      <onefingergeometry digit="4" side="left" tipratio="1.079"/>
      <onefingergeometry digit="5" side="left" tipratio="1.273"/>
      <onefingergeometry digit="1" side="right" tipratio="0.779"/>
      <onefingergeometry digit="2" side="right" tipratio="1.176"/>
      <onefingergeometry digit="3" side="right" tipratio="0.976"/>
      <onefingergeometry digit="4" side="right" tipratio="1.079"/>
      <onefingergeometry digit="5" side="right" tipratio="1.273"/>
    </fingergeometry>
  </avatargeometry>
</config>
