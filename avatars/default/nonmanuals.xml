<?xml version="1.0" encoding="UTF-8"?>
<nonmanuals>
  <sampa phonemes="aA{V6">
    <morph name="aaa" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="a:A:3:">
    <morph name="aaa" timing="m t m m t"/>
  </sampa>
  <sampa phonemes="eE@">
    <par_morph>
      <morph name="eee" timing="m t - m t" amount="0.6"/>
      <morph name="aaa" timing="m t - m t" amount="0.3"/>
    </par_morph>
  </sampa>
  <sampa phonemes="iIj">
    <morph name="eee" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="i:e:">
    <morph name="eee" timing="m t m m t"/>
  </sampa>
  <sampa phonemes="oOQ">
    <morph name="ooo" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="o:O:u:">
    <morph name="ooo" timing="m t m m t"/>
  </sampa>
  <sampa phonemes="uUy">
    <par_morph>
      <morph name="ooo" timing="m t - m t" amount="0.8"/>
      <morph name="pout" timing="m t - m t" amount="0.5"/>
    </par_morph>
  </sampa>
  <sampa phonemes="wH">
    <morph name="pout" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="pbm">
    <morph name="mbp" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="fv">
    <morph name="fv" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="TD">
    <morph name="th" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="tdnlrR">
    <morph name="dtnl" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="kgNhx">
    <morph name="cgng" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="szSZ">
    <morph name="jsch" timing="m t - m t"/>
  </sampa>
  <sampa phonemes="t_Sd_Z">
    <par_morph>
      <morph name="jsch" timing="m t - m t"/>
      <morph name="pout" timing="m t - m t" amount="0.3"/>
    </par_morph>
  </sampa>
  <mouth_gesture sigmlName="C01">
    <morph name="puff" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="C02">
    <par_morph>
      <morph name="puff" timing="x m t - m t x"/>
      <morph name="lpuf" timing="x m t - m t x"/>
    </par_morph>
  </mouth_gesture>
  <mouth_gesture sigmlName="C04">
    <morph name="pufr" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="C07">
    <morph name="suck" timing="x m t - m t x" amount="0.8"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="C09">
    <morph name="chkr" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="D05">
    <morph name="cgng" timing="f t - f t"/>
    <morph name="cgng" timing="f t - f t"/>
    <morph name="cgng" timing="f t - f t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="J01">
    <morph name="jawl" timing="m t - m t"/>
    <morph name="jawr" timing="m t - m t"/>
    <morph name="jawl" timing="m t - m t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="J02">
    <morph name="jawd" timing="f t - f t" amount="0.4"/>
    <morph name="jawd" timing="f t - f t" amount="0.4"/>
    <morph name="jawd" timing="f t - f t" amount="0.4"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="J03">
    <par_morph>
      <morph name="aaa" timing="x m t - m t x" amount="0.6"/>
      <morph name="jawf" timing="x m t - m t x"/>
    </par_morph>
  </mouth_gesture>
  <mouth_gesture sigmlName="L04">
    <morph name="kiss" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="L09">
    <morph name="mbp" timing="f t - f t"/>
    <morph name="aaa" timing="m t - m t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="L11">
    <morph name="mbp" timing="f t - f t"/>
    <morph name="aaa" timing="m t - m t" amount="0.8"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="L12">
    <morph name="mbp" timing="f t - f t"/>
    <morph name="eee" timing="m t - m t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="L23">
    <morph name="mbp" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="L26">
    <morph name="ulpr" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="L31">
    <par_morph>
      <morph name="mbp" timing="x m t - m t x"/>
      <morph name="llpc" timing="x m t - m t x"/>
    </par_morph>
  </mouth_gesture>
  <mouth_gesture sigmlName="L34">
    <morph name="smlc" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="T01">
    <morph name="tulp" timing="m t - m t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="T04">
    <morph name="tngo" timing="f t - f t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="T06">
    <morph name="tngo" timing="f t - f t"/>
    <morph name="tngo" timing="f t - f t"/>
    <morph name="tngo" timing="f t - f t"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="T12">
    <morph name="tngr" timing="x m t - m t x"/>
  </mouth_gesture>
  <mouth_gesture sigmlName="T17">
    <par_morph>
      <morph name="aaa" timing="m t - m t" amount="0.7"/>
      <morph name="tngo" timing="f t - f t"/>
    </par_morph>
  </mouth_gesture>
  <mouth_gesture sigmlName="sad">
    <par_morph>
      <morph name="llpc" timing="x m t - m t x" amount="0.6"/>
      <morph name="sad" timing="x m t - m t x"/>
    </par_morph>
  </mouth_gesture>
  <eye_brows sigmlName="RB">
    <par_morph>
      <morph name="lbru" timing="x m t - m t x"/>
      <morph name="rbru" timing="x m t - m t x"/>
    </par_morph>
  </eye_brows>
  <eye_brows sigmlName="RR">
    <morph name="rbru" timing="x m t - m t x"/>
  </eye_brows>
  <eye_brows sigmlName="RL">
    <morph name="lbru" timing="x m t - m t x"/>
  </eye_brows>
  <eye_brows sigmlName="FU">
    <par_morph>
      <morph name="lbrd" timing="x m t - m t x"/>
      <morph name="rbrd" timing="x m t - m t x"/>
    </par_morph>
  </eye_brows>
  <eye_lids sigmlName="WB">
    <par_morph>
      <morph name="eywl" timing="x m t - m t x"/>
      <morph name="eywr" timing="x m t - m t x"/>
    </par_morph>
  </eye_lids>
  <eye_lids sigmlName="WR">
    <morph name="eywr" timing="x m t - m t x"/>
  </eye_lids>
  <eye_lids sigmlName="WL">
    <morph name="eywl" timing="x m t - m t x"/>
  </eye_lids>
  <eye_lids sigmlName="SB">
    <par_morph>
      <morph name="eyls" timing="x m t - m t x"/>
      <morph name="eyrs" timing="x m t - m t x"/>
    </par_morph>
  </eye_lids>
  <eye_lids sigmlName="SR">
    <morph name="eyrs" timing="x m t - m t x"/>
  </eye_lids>
  <eye_lids sigmlName="SL">
    <morph name="eyls" timing="x m t - m t x"/>
  </eye_lids>
  <eye_lids sigmlName="CB">
    <par_morph>
      <morph name="eylc" timing="x m t - m t x"/>
      <morph name="eyrc" timing="x m t - m t x"/>
    </par_morph>
  </eye_lids>
  <eye_lids sigmlName="CR">
    <morph name="eyrc" timing="x m t - m t x"/>
  </eye_lids>
  <eye_lids sigmlName="CL">
    <morph name="eylc" timing="x m t - m t x"/>
  </eye_lids>
  <eye_lids sigmlName="TB">
    <par_morph>
      <morph name="eylc" timing="x m t - m t x"/>
      <morph name="eyrc" timing="x m t - m t x"/>
      <morph name="eyls" timing="x m t - m t x"/>
      <morph name="eyrs" timing="x m t - m t x"/>
    </par_morph>
  </eye_lids>
  <eye_lids sigmlName="TR">
    <par_morph>
      <morph name="eyrc" timing="x m t - m t x"/>
      <morph name="eyrs" timing="x m t - m t x"/>
    </par_morph>
  </eye_lids>
  <eye_lids sigmlName="TL">
    <par_morph>
      <morph name="eylc" timing="x m t - m t x"/>
      <morph name="eyls" timing="x m t - m t x"/>
    </par_morph>
  </eye_lids>
  <eye_lids sigmlName="BB">
    <par_morph>
      <morph name="eylc" timing="f t - f t"/>
      <morph name="eyrc" timing="f t - f t"/>
    </par_morph>
  </eye_lids>
  <nose sigmlName="WR">
    <morph name="nswr" timing="x m t - m t x"/>
  </nose>
  <nose sigmlName="TW">
    <morph name="nsps" timing="f t - f t"/>
    <morph name="nsps" timing="f t - f t"/>
  </nose>
  <nose sigmlName="WI">
    <morph name="nsfl" timing="x m t - m t x"/>
  </nose>
  <eye_gaze sigmlName="UP">
    <par_morph>
      <morph name="LEU" timing="x m t - m t x" amount="0.2"/>
      <morph name="REU" timing="x m t - m t x" amount="0.2"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="DN">
    <par_morph>
      <morph name="LEU" timing="x m t - m t x" amount="-0.25"/>
      <morph name="REU" timing="x m t - m t x" amount="-0.25"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="RI">
    <par_morph>
      <morph name="LER" timing="x m t - m t x" amount="0.3"/>
      <morph name="RER" timing="x m t - m t x" amount="0.3"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="LE">
    <par_morph>
      <morph name="LER" timing="x m t - m t x" amount="-0.3"/>
      <morph name="RER" timing="x m t - m t x" amount="-0.3"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="RU">
    <par_morph>
      <morph name="LER" timing="x m t - m t x" amount="0.25"/>
      <morph name="RER" timing="x m t - m t x" amount="0.25"/>
      <morph name="LEU" timing="x m t - m t x" amount="0.15"/>
      <morph name="REU" timing="x m t - m t x" amount="0.15"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="LU">
    <par_morph>
      <morph name="LER" timing="x m t - m t x" amount="-0.25"/>
      <morph name="RER" timing="x m t - m t x" amount="-0.25"/>
      <morph name="LEU" timing="x m t - m t x" amount="0.15"/>
      <morph name="REU" timing="x m t - m t x" amount="0.15"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="RD">
    <par_morph>
      <morph name="LER" timing="x m t - m t x" amount="0.25"/>
      <morph name="RER" timing="x m t - m t x" amount="0.25"/>
      <morph name="LEU" timing="x m t - m t x" amount="-0.2"/>
      <morph name="REU" timing="x m t - m t x" amount="-0.2"/>
    </par_morph>
  </eye_gaze>
  <eye_gaze sigmlName="LD">
    <par_morph>
      <morph name="LER" timing="x m t - m t x" amount="-0.25"/>
      <morph name="RER" timing="x m t - m t x" amount="-0.25"/>
      <morph name="LEU" timing="x m t - m t x" amount="-0.2"/>
      <morph name="REU" timing="x m t - m t x" amount="-0.2"/>
    </par_morph>
  </eye_gaze>
  <head_movement sigmlName="NO">
    <morph name="HTLF" timing="f t - f t" amount="0.08"/>
    <morph name="HTLF" timing="f t - f t" amount="-0.04"/>
    <morph name="HTLF" timing="f t - f t" amount="0.08"/>
    <morph name="HTLF" timing="f t - f t" amount="-0.04"/>
  </head_movement>
  <head_movement sigmlName="SH">
    <morph name="HTRR" timing="f t - f t" amount="0.08"/>
    <morph name="HTRR" timing="f t - f t" amount="-0.08"/>
    <morph name="HTRR" timing="f t - f t" amount="0.08"/>
    <morph name="HTRR" timing="f t - f t" amount="-0.08"/>
  </head_movement>
  <head_movement sigmlName="SR">
    <morph name="HTRR" timing="x m t - m t x" amount="0.15"/>
  </head_movement>
  <head_movement sigmlName="SL">
    <morph name="HTRR" timing="x m t - m t x" amount="-0.15"/>
  </head_movement>
  <head_movement sigmlName="TR">
    <morph name="HTLR" timing="x m t - m t x" amount="0.12"/>
  </head_movement>
  <head_movement sigmlName="TL">
    <morph name="HTLR" timing="x m t - m t x" amount="-0.12"/>
  </head_movement>
  <head_movement sigmlName="NF">
    <morph name="HTLF" timing="x m t - m t x" amount="0.2"/>
  </head_movement>
  <head_movement sigmlName="NB">
    <morph name="HTLF" timing="x m t - m t x" amount="-0.2"/>
  </head_movement>
  <head_movement sigmlName="PF">
    <morph name="HPSF" timing="x m t - m t x" amount="0.2"/>
  </head_movement>
  <head_movement sigmlName="PB">
    <morph name="HPSF" timing="x m t - m t x" amount="-0.2"/>
  </head_movement>
  <head_movement sigmlName="NU">
    <morph name="HTLF" timing="m t - m t" amount="-0.1"/>
  </head_movement>
  <head_movement sigmlName="ND">
    <morph name="HTLF" timing="m t - m t" amount="0.1"/>
  </head_movement>
  <body_movement sigmlName="RR">
    <par_morph>
      <morph name="BTRR" timing="x m t - m t x" amount="0.5"/>
      <morph name="HTRR" timing="x m t - m t x" amount="-0.4"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="RL">
    <par_morph>
      <morph name="BTRR" timing="x m t - m t x" amount="-0.5"/>
      <morph name="HTRR" timing="x m t - m t x" amount="0.4"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="TR">
    <par_morph>
      <morph name="BTLR" timing="x m t - m t x" amount="0.1"/>
      <morph name="HTLR" timing="x m t - m t x" amount="-0.06"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="TL">
    <par_morph>
      <morph name="BTLR" timing="x m t - m t x" amount="-0.1"/>
      <morph name="HTLR" timing="x m t - m t x" amount="0.06"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="TF">
    <par_morph>
      <morph name="BTLF" timing="x m t - m t x" amount="0.22"/>
      <morph name="HTLF" timing="x m t - m t x" amount="-0.15"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="TB">
    <par_morph>
      <morph name="BTLF" timing="x m t - m t x" amount="-0.18"/>
      <morph name="HTLF" timing="x m t - m t x" amount="0.12"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="RD">
    <par_morph>
      <morph name="BTLF" timing="x m t - m t x" amount="0.22"/>
      <morph name="HTLF" timing="x m t - m t x" amount="-0.1"/>
    </par_morph>
  </body_movement>
  <body_movement sigmlName="SI">
    <morph name="BTLF" timing="m t - m t" amount="-0.06"/>
  </body_movement>
  <shoulder_movement sigmlName="UL">
    <morph name="LSR" timing="x m t - m t x" amount="0.15"/>
  </shoulder_movement>
  <shoulder_movement sigmlName="UR">
    <morph name="RSR" timing="x m t - m t x" amount="0.15"/>
  </shoulder_movement>
  <shoulder_movement sigmlName="UB">
    <par_morph>
      <morph name="LSR" timing="x m t - m t x" amount="0.15"/>
      <morph name="RSR" timing="x m t - m t x" amount="0.15"/>
    </par_morph>
  </shoulder_movement>
  <shoulder_movement sigmlName="HL">
    <morph name="LSF" timing="x m t - m t x" amount="0.3"/>
  </shoulder_movement>
  <shoulder_movement sigmlName="HR">
    <morph name="RSF" timing="x m t - m t x" amount="0.3"/>
  </shoulder_movement>
  <shoulder_movement sigmlName="HB">
    <par_morph>
      <morph name="LSF" timing="x m t - m t x" amount="0.3"/>
      <morph name="RSF" timing="x m t - m t x" amount="0.3"/>
    </par_morph>
  </shoulder_movement>
  <shoulder_movement sigmlName="SL">
    <morph name="LSR" timing="m t m s t" amount="0.15"/>
  </shoulder_movement>
  <shoulder_movement sigmlName="SR">
    <morph name="RSR" timing="m t m s t" amount="0.15"/>
  </shoulder_movement>
  <shoulder_movement sigmlName="SB">
    <par_morph>
      <morph name="LSR" timing="m t m s t" amount="0.15"/>
      <morph name="RSR" timing="m t m s t" amount="0.15"/>
    </par_morph>
  </shoulder_movement>
</nonmanuals>
