<?xml version="1.0" encoding="UTF-8"?>
<avatarStaticData version="1.0">
  <avatar name="arp-default" version="1.0">
    <skeleton scale="0.010000">
      <joint name="ROOT" position="0.000000 0.000000 0.000000" rotation="0.000000 0.000000 0.707107 0.707107">
        <feature name="T-LS" position="44.579 -16.510 13.833"/>
        <feature name="T-LC" position="34.326 -8.255 21.655"/>
        <feature name="T-LA" position="20.194 -8.255 18.634"/>
        <feature name="T-LB" position="6.018 -8.255 18.312"/>
        <feature name="T-CS" position="44.579 0.000 16.430"/>
        <feature name="T-CC" position="34.326 0.000 19.734"/>
        <feature name="T-CA" position="20.194 0.000 20.222"/>
        <feature name="T-CB" position="6.018 0.000 19.682"/>
        <feature name="T-RS" position="44.579 16.510 13.833"/>
        <feature name="T-RC" position="34.326 8.255 21.653"/>
        <feature name="T-RA" position="20.194 8.255 18.634"/>
        <feature name="T-RB" position="6.018 8.255 18.312"/>
        <feature name="T-LLC" position="34.326 -14.264 5.503"/>
        <feature name="T-LLA" position="20.194 -10.112 5.633"/>
        <feature name="T-LLB" position="6.018 -14.548 7.080"/>
        <feature name="T-RRC" position="34.326 14.264 5.503"/>
        <feature name="T-RRA" position="20.194 10.112 5.633"/>
        <feature name="T-RRB" position="6.018 14.548 7.080"/>
        <feature name="T-armhang-L" position="-26.747 -18.099 9.436"/>
        <feature name="T-armhang-R" position="-26.747 18.099 9.436"/>
        <joint name="SPI1" position="0.241250 0.000000 8.028875" rotation="0.000000 0.081308 0.000000 0.996689">
          <joint name="SPI2" position="14.457400 0.000001 0.000000" rotation="0.000000 -0.076714 0.000000 0.997053">
            <joint name="SPI3" position="22.604544 0.000002 0.000000" rotation="0.000000 -0.042186 0.000000 0.999110">
              <joint name="NEC1" position="16.573399 0.000000 0.000000" rotation="0.000000 -0.148931 0.000000 0.988848">
                <joint name="HEAD" position="10.973156 0.000000 -0.000001" rotation="0.000000 0.185989 0.000000 0.982552">
                  <feature name="S-headtop-C" position="14.329 0.000 0.417"/>
                  <feature name="S-headtop-F" position="11.880 0.000 7.042"/>
                  <feature name="S-headtop-FL" position="11.592 -4.394 4.811"/>
                  <feature name="S-headtop-L" position="11.315 -5.819 0.417"/>
                  <feature name="S-headtop-BL" position="11.782 -4.585 -4.168"/>
                  <feature name="S-headtop-B" position="12.045 0.000 -6.442"/>
                  <feature name="S-headtop-BR" position="11.782 4.585 -4.168"/>
                  <feature name="S-headtop-R" position="11.315 5.819 0.417"/>
                  <feature name="S-headtop-FR" position="11.592 4.394 4.811"/>
                  <feature name="S-forehead-C" position="7.414 0.000 9.528"/>
                  <feature name="S-forehead-L" position="7.414 -3.336 8.750"/>
                  <feature name="S-forehead-R" position="7.414 3.336 8.746"/>
                  <feature name="S-eyebrows-C" position="5.689 0.000 9.823"/>
                  <feature name="S-eyebrows-L" position="5.689 -3.796 9.038"/>
                  <feature name="S-eyebrows-R" position="5.689 3.796 9.035"/>
                  <feature name="S-eyes-L" position="3.791 -2.875 8.792"/>
                  <feature name="S-eyes-R" position="3.791 2.875 8.792"/>
                  <feature name="S-eyes-C" position="3.791 0.000 9.685"/>
                  <feature name="S-uppereyelid-L" position="4.596 -2.875 9.053"/>
                  <feature name="S-uppereyelid-R" position="4.596 2.875 9.047"/>
                  <feature name="S-lowereyelid-L" position="2.928 -2.875 8.700"/>
                  <feature name="S-lowereyelid-R" position="2.928 2.875 8.673"/>
                  <feature name="S-nose-C" position="0.241 0.000 11.341"/>
                  <feature name="S-nose-L" position="0.241 -1.323 10.383"/>
                  <feature name="S-nose-R" position="0.241 1.323 10.379"/>
                  <feature name="S-nostrils-C" position="-0.622 0.000 10.602"/>
                  <feature name="S-nostrils-L" position="-0.622 -0.633 10.212"/>
                  <feature name="S-nostrils-R" position="-0.622 0.633 10.207"/>
                  <feature name="S-lips-C" position="-2.759 0.000 9.931"/>
                  <feature name="S-lips-L" position="-2.759 -2.185 9.383"/>
                  <feature name="S-lips-R" position="-2.759 2.185 9.397"/>
                  <feature name="S-upperlip-C" position="-1.959 0.000 10.778"/>
                  <feature name="S-upperlip-L" position="-1.959 -1.265 10.316"/>
                  <feature name="S-upperlip-R" position="-1.959 1.265 10.346"/>
                  <feature name="S-lowerlip-C" position="-3.459 0.000 10.375"/>
                  <feature name="S-lowerlip-L" position="-3.459 -1.265 9.977"/>
                  <feature name="S-lowerlip-R" position="-3.459 1.265 10.008"/>
                  <feature name="S-tongue-C" position="-2.874 0.000 8.495"/>
                  <feature name="S-teeth-C" position="-2.759 0.000 9.054"/>
                  <feature name="S-upperteeth-C" position="-2.357 0.000 9.093"/>
                  <feature name="S-lowerteeth-C" position="-3.047 0.000 9.015"/>
                  <feature name="S-chin-C" position="-5.702 0.000 9.496"/>
                  <feature name="S-chin-L" position="-5.472 -2.128 8.646"/>
                  <feature name="S-chin-R" position="-5.472 2.128 8.646"/>
                  <feature name="S-underchin-C" position="-6.861 0.000 6.631"/>
                  <feature name="S-chinhollow-C" position="-4.437 0.000 9.640"/>
                  <feature name="S-chinextent-C" position="-6.834 0.000 7.310"/>
                  <feature name="S-ear-L" position="2.756 -7.048 0.417"/>
                  <feature name="S-ear-R" position="2.756 7.048 0.417"/>
                  <feature name="S-eartop-L" position="5.631 -6.977 0.417"/>
                  <feature name="S-eartop-R" position="5.631 6.978 0.417"/>
                  <feature name="S-earlobe-L" position="0.168 -7.431 0.417"/>
                  <feature name="S-earlobe-R" position="0.168 7.431 0.417"/>
                  <feature name="S-cheek-L" position="-0.104 -4.083 8.411"/>
                  <feature name="S-cheek-R" position="-0.104 4.083 8.411"/>
                  <feature name="S-cheekbone-L" position="2.181 -4.601 7.973"/>
                  <feature name="S-cheekbone-R" position="2.181 4.601 7.964"/>
                  <feature name="S-gonion-L" position="-0.522 -6.181 3.227"/>
                  <feature name="S-gonion-R" position="-0.522 6.181 3.227"/>
                  <feature name="S-skullback-C" position="5.459 0.000 -8.985"/>
                  <feature name="S-necktopback-C" position="-5.411 0.000 -5.681"/>
                  <feature name="S-upperorbit-L" position="4.883 -2.875 9.301"/>
                  <feature name="S-upperorbit-R" position="4.883 2.875 9.264"/>
                  <feature name="S-lowerorbit-L" position="2.583 -2.875 8.628"/>
                  <feature name="S-lowerorbit-R" position="2.583 2.875 8.603"/>
                  <feature name="S-innerorbit-L" position="3.791 -1.610 8.761"/>
                  <feature name="S-innerorbit-R" position="3.791 1.610 8.736"/>
                  <feature name="S-outerorbit-L" position="3.791 -4.198 8.224"/>
                  <feature name="S-outerorbit-R" position="3.791 4.198 8.223"/>
                  <feature name="S-cornea-L" position="3.791 -2.875 8.792"/>
                  <feature name="S-cornea-R" position="3.791 2.875 8.792"/>
                  <joint name="LEYE" position="3.790772 -2.875437 7.229813" rotation="0.000000 0.000000 0.000000 1.000000">
                    <joint name="EN14" position="0.999999 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                  </joint>
                  <joint name="REYE" position="3.790772 2.875437 7.229813" rotation="0.000000 0.000000 0.000000 1.000000">
                    <joint name="EN15" position="0.999999 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                  </joint>
                </joint>
              </joint>
              <joint name="LCLR" position="9.714019 -2.272438 2.343706" rotation="0.445290 -0.513540 -0.554529 0.480095">
                <feature name="A-LST" position="14.385 0.000 -4.983"/>
                <joint name="LUPA" position="14.384662 0.000000 0.000000" rotation="-0.001537 -0.340884 0.007379 0.940075">
                  <feature name="A-LSI" position="4.620 0.043 5.276"/>
                  <feature name="A-LSO" position="0.000 0.000 -4.816"/>
                  <feature name="A-LSF" position="0.000 5.428 0.000"/>
                  <feature name="A-LSB" position="0.000 -6.519 0.000"/>
                  <feature name="A-LUI" position="11.960 0.000 3.886"/>
                  <feature name="A-LUO" position="11.960 0.000 -3.623"/>
                  <feature name="A-LUF" position="11.960 4.135 0.000"/>
                  <feature name="A-LUB" position="11.960 -4.482 0.000"/>
                  <joint name="LLRA" position="23.920609 0.000001 0.000001" rotation="-0.655017 -0.242389 0.261901 0.666039">
                    <feature name="A-LEI" position="0.000 -3.721 0.000"/>
                    <feature name="A-LEO" position="0.000 3.011 0.000"/>
                    <feature name="A-LEF" position="0.000 0.000 5.453"/>
                    <feature name="A-LEB" position="0.000 0.000 -3.213"/>
                    <feature name="A-LLI" position="11.505 -3.282 0.000"/>
                    <feature name="A-LLO" position="11.505 2.981 0.000"/>
                    <feature name="A-LLF" position="11.505 0.000 2.743"/>
                    <feature name="A-LLB" position="11.505 0.000 -3.195"/>
                    <joint name="LWRI" position="23.010279 0.000001 0.000000" rotation="-0.004495 -0.050040 -0.022630 0.998481">
                      <feature name="A-LWI" position="0.000 -1.776 0.000"/>
                      <feature name="A-LWO" position="0.000 1.589 0.000"/>
                      <feature name="A-LWF" position="0.000 0.000 2.340"/>
                      <feature name="A-LWB" position="0.000 0.000 -2.406"/>
                      <feature name="H-LR" position="6.065 0.870 -1.774"/>
                      <feature name="H-LU" position="6.091 0.840 1.548"/>
                      <feature name="H-LP" position="5.949 -1.621 0.000"/>
                      <feature name="H-LD" position="5.949 1.119 0.000"/>
                      <joint name="LTH1" position="3.592999 -0.335755 2.363045" rotation="-0.185558 0.469606 0.317199 -0.802760">
                        <feature name="H-L1-J1-P" position="0.000 -2.763 0.000"/>
                        <feature name="H-L1-J1-D" position="0.000 1.215 0.000"/>
                        <feature name="H-L1-J1-R" position="-0.611 1.139 -2.011"/>
                        <feature name="H-L1-J1-U" position="0.000 0.000 1.884"/>
                        <feature name="H-L1-B1-P" position="1.500 -2.221 0.000"/>
                        <feature name="H-L1-B1-D" position="1.500 1.299 0.000"/>
                        <feature name="H-L1-B1-R" position="2.179 -0.929 -2.282"/>
                        <feature name="H-L1-B1-U" position="1.500 0.000 1.555"/>
                        <joint name="LTH2" position="3.000852 0.000000 0.000000" rotation="0.119729 -0.161591 -0.112340 -0.973105">
                          <feature name="H-L1-J2-P" position="0.000 -1.147 0.000"/>
                          <feature name="H-L1-J2-D" position="0.000 1.256 0.000"/>
                          <feature name="H-L1-J2-R" position="0.000 0.000 -2.778"/>
                          <feature name="H-L1-J2-U" position="0.000 0.000 0.946"/>
                          <feature name="H-L1-B2-P" position="1.756 -0.949 0.000"/>
                          <feature name="H-L1-B2-D" position="1.756 0.789 0.000"/>
                          <feature name="H-L1-B2-R" position="1.756 0.000 -1.317"/>
                          <feature name="H-L1-B2-U" position="1.756 0.000 0.561"/>
                          <joint name="LTH3" position="3.511039 0.000000 0.000000" rotation="-0.087875 0.143326 -0.026874 0.985400">
                            <feature name="H-L1-J3-P" position="0.000 -0.740 0.000"/>
                            <feature name="H-L1-J3-D" position="0.000 0.596 0.000"/>
                            <feature name="H-L1-J3-R" position="0.000 0.000 -1.316"/>
                            <feature name="H-L1-J3-U" position="0.000 0.000 0.398"/>
                            <feature name="H-L1-B3-P" position="1.368 -0.826 0.000"/>
                            <feature name="H-L1-B3-D" position="1.368 0.623 0.000"/>
                            <feature name="H-L1-B3-R" position="1.368 0.000 -1.065"/>
                            <feature name="H-L1-B3-U" position="1.368 0.000 0.236"/>
                            <feature name="H-L1-TIP" position="2.850 0.000 0.000"/>
                            <joint name="EN06" position="2.735961 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="LMC2" position="3.099227 -0.188929 0.307749" rotation="-0.033600 0.280251 0.453442 0.845412">
                        <joint name="LIF1" position="1.663834 -5.141016 4.850626" rotation="0.004270 -0.306133 -0.584155 0.751683">
                          <feature name="H-L2-J1-P" position="0.000 -1.547 0.000"/>
                          <feature name="H-L2-J1-D" position="0.000 0.356 0.000"/>
                          <feature name="H-L2-J1-R" position="-0.012 0.139 -0.892"/>
                          <feature name="H-L2-J1-U" position="0.000 0.000 0.537"/>
                          <feature name="H-L2-B1-P" position="1.254 -1.480 0.000"/>
                          <feature name="H-L2-B1-D" position="1.254 0.316 0.000"/>
                          <feature name="H-L2-B1-R" position="1.254 0.000 -0.821"/>
                          <feature name="H-L2-B1-U" position="1.254 0.000 0.507"/>
                          <joint name="LIF2" position="2.507682 0.000000 0.000000" rotation="-0.036902 0.036583 -0.103455 0.993276">
                            <feature name="H-L2-J2-P" position="0.000 -1.402 0.000"/>
                            <feature name="H-L2-J2-D" position="0.000 0.366 0.000"/>
                            <feature name="H-L2-J2-R" position="0.000 0.000 -0.898"/>
                            <feature name="H-L2-J2-U" position="0.000 0.000 0.587"/>
                            <feature name="H-L2-B2-P" position="1.119 -1.347 0.000"/>
                            <feature name="H-L2-B2-D" position="1.119 0.323 0.000"/>
                            <feature name="H-L2-B2-R" position="1.119 0.000 -0.792"/>
                            <feature name="H-L2-B2-U" position="1.119 0.000 0.559"/>
                            <joint name="LIF3" position="2.238751 0.000000 0.000000" rotation="0.019943 -0.010655 0.065599 -0.997590">
                              <feature name="H-L2-J3-P" position="0.000 -1.190 0.000"/>
                              <feature name="H-L2-J3-D" position="0.000 0.350 0.000"/>
                              <feature name="H-L2-J3-R" position="0.000 0.000 -0.747"/>
                              <feature name="H-L2-J3-U" position="0.000 0.000 0.562"/>
                              <feature name="H-L2-B3-P" position="1.316 -0.934 0.000"/>
                              <feature name="H-L2-B3-D" position="1.316 0.293 0.000"/>
                              <feature name="H-L2-B3-R" position="1.316 0.000 -0.752"/>
                              <feature name="H-L2-B3-U" position="1.316 0.000 0.606"/>
                              <feature name="H-L2-TIP" position="2.614 0.000 0.000"/>
                              <joint name="EN05" position="2.632693 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="LMC3" position="3.099227 -0.188929 0.307749" rotation="0.003132 0.022598 0.013777 0.999645">
                        <joint name="LMF1" position="6.824685 -0.000012 -0.000004" rotation="-0.028216 0.049338 -0.185847 0.980933">
                          <feature name="H-L3-J1-P" position="0.010 0.166 0.426"/>
                          <feature name="H-L3-J1-D" position="0.000 0.348 0.000"/>
                          <feature name="H-L3-J1-R" position="0.000 0.000 -0.849"/>
                          <feature name="H-L3-J1-U" position="0.000 0.000 0.686"/>
                          <feature name="H-L3-B1-P" position="1.572 0.029 -0.484"/>
                          <feature name="H-L3-B1-D" position="1.645 0.272 0.000"/>
                          <feature name="H-L3-B1-R" position="1.645 0.000 -0.524"/>
                          <feature name="H-L3-B1-U" position="1.645 0.000 0.565"/>
                          <joint name="LMF2" position="3.289490 0.000000 0.000000" rotation="-0.006758 -0.026247 -0.053047 0.998224">
                            <feature name="H-L3-J2-P" position="0.000 -1.412 0.000"/>
                            <feature name="H-L3-J2-D" position="0.000 0.351 0.000"/>
                            <feature name="H-L3-J2-R" position="0.000 0.000 -0.626"/>
                            <feature name="H-L3-J2-U" position="0.000 0.000 0.816"/>
                            <feature name="H-L3-B2-P" position="1.344 -1.331 0.000"/>
                            <feature name="H-L3-B2-D" position="1.344 0.265 0.000"/>
                            <feature name="H-L3-B2-R" position="1.344 0.000 -0.523"/>
                            <feature name="H-L3-B2-U" position="1.344 0.000 0.637"/>
                            <joint name="LMF3" position="2.688554 0.000000 0.000000" rotation="-0.008671 0.020618 -0.065146 0.997625">
                              <feature name="H-L3-J3-P" position="0.000 -1.082 0.000"/>
                              <feature name="H-L3-J3-D" position="0.000 0.311 0.000"/>
                              <feature name="H-L3-J3-R" position="0.000 0.000 -0.584"/>
                              <feature name="H-L3-J3-U" position="0.000 0.000 0.649"/>
                              <feature name="H-L3-B3-P" position="1.312 -0.892 0.000"/>
                              <feature name="H-L3-B3-D" position="1.312 0.302 0.000"/>
                              <feature name="H-L3-B3-R" position="1.312 0.000 -0.619"/>
                              <feature name="H-L3-B3-U" position="1.312 0.000 0.779"/>
                              <feature name="H-L3-TIP" position="2.482 0.000 0.000"/>
                              <joint name="EN04" position="2.624982 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="LMC4" position="3.573925 -0.335074 -1.753488" rotation="0.007357 0.010976 0.030709 0.999441">
                        <joint name="LRF1" position="5.806088 0.000000 0.000000" rotation="-0.014405 0.143681 -0.185743 0.971930">
                          <feature name="H-L4-J1-P" position="-0.144 0.093 0.392"/>
                          <feature name="H-L4-J1-D" position="0.000 0.345 0.000"/>
                          <feature name="H-L4-J1-R" position="0.000 0.000 -0.861"/>
                          <feature name="H-L4-J1-U" position="0.000 0.000 0.593"/>
                          <feature name="H-L4-B1-P" position="1.408 0.129 0.346"/>
                          <feature name="H-L4-B1-D" position="1.443 0.257 0.000"/>
                          <feature name="H-L4-B1-R" position="1.443 0.000 -0.612"/>
                          <feature name="H-L4-B1-U" position="1.443 0.000 0.558"/>
                          <joint name="LRF2" position="2.886630 0.000000 0.000000" rotation="0.002276 -0.034325 -0.065076 0.997287">
                            <feature name="H-L4-J2-P" position="0.000 -1.280 0.000"/>
                            <feature name="H-L4-J2-D" position="0.000 0.334 0.000"/>
                            <feature name="H-L4-J2-R" position="0.000 0.000 -0.637"/>
                            <feature name="H-L4-J2-U" position="0.000 0.000 0.702"/>
                            <feature name="H-L4-B2-P" position="1.204 -1.180 0.000"/>
                            <feature name="H-L4-B2-D" position="1.204 0.290 0.000"/>
                            <feature name="H-L4-B2-R" position="1.204 0.000 -0.603"/>
                            <feature name="H-L4-B2-U" position="1.204 0.000 0.559"/>
                            <joint name="LRF3" position="2.408647 0.000000 0.000000" rotation="0.001689 0.030373 -0.054512 0.998050">
                              <feature name="H-L4-J3-P" position="0.000 -1.051 0.000"/>
                              <feature name="H-L4-J3-D" position="0.000 0.278 0.000"/>
                              <feature name="H-L4-J3-R" position="0.000 0.000 -0.643"/>
                              <feature name="H-L4-J3-U" position="0.000 0.000 0.516"/>
                              <feature name="H-L4-B3-P" position="1.299 -0.863 0.000"/>
                              <feature name="H-L4-B3-D" position="1.299 0.250 0.000"/>
                              <feature name="H-L4-B3-R" position="1.299 0.000 -0.686"/>
                              <feature name="H-L4-B3-U" position="1.299 0.000 0.672"/>
                              <feature name="H-L4-TIP" position="2.592 0.000 0.000"/>
                              <joint name="EN03" position="2.598517 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="LMC5" position="3.573925 -0.335074 -1.753488" rotation="-0.000671 0.185156 -0.011189 0.982645">
                        <joint name="LPF1" position="5.237720 0.000000 0.000000" rotation="0.029705 0.031751 -0.185618 0.981660">
                          <feature name="H-L5-J1-P" position="-0.093 0.010 -0.537"/>
                          <feature name="H-L5-J1-D" position="0.000 0.362 0.000"/>
                          <feature name="H-L5-J1-R" position="0.000 0.000 -0.560"/>
                          <feature name="H-L5-J1-U" position="0.032 0.299 0.534"/>
                          <feature name="H-L5-B1-P" position="1.035 -1.101 0.000"/>
                          <feature name="H-L5-B1-D" position="1.035 0.342 0.000"/>
                          <feature name="H-L5-B1-R" position="1.035 0.000 -0.593"/>
                          <feature name="H-L5-B1-U" position="1.035 0.000 0.607"/>
                          <joint name="LPF2" position="2.069262 0.000000 0.000000" rotation="0.012333 -0.033350 -0.077624 0.996348">
                            <feature name="H-L5-J2-P" position="0.000 -1.032 0.000"/>
                            <feature name="H-L5-J2-D" position="0.000 0.368 0.000"/>
                            <feature name="H-L5-J2-R" position="0.000 0.000 -0.562"/>
                            <feature name="H-L5-J2-U" position="0.000 0.000 0.637"/>
                            <feature name="H-L5-B2-P" position="0.759 -0.918 0.000"/>
                            <feature name="H-L5-B2-D" position="0.759 0.353 0.000"/>
                            <feature name="H-L5-B2-R" position="0.759 0.000 -0.545"/>
                            <feature name="H-L5-B2-U" position="0.759 0.000 0.565"/>
                            <joint name="LPF3" position="1.517126 0.000000 0.000000" rotation="-0.001160 0.012813 0.008417 0.999882">
                              <feature name="H-L5-J3-P" position="0.000 -0.785 0.000"/>
                              <feature name="H-L5-J3-D" position="0.000 0.341 0.000"/>
                              <feature name="H-L5-J3-R" position="0.000 0.000 -0.588"/>
                              <feature name="H-L5-J3-U" position="0.000 0.000 0.523"/>
                              <feature name="H-L5-B3-P" position="0.966 -0.775 0.000"/>
                              <feature name="H-L5-B3-D" position="0.966 0.223 0.000"/>
                              <feature name="H-L5-B3-R" position="0.966 0.000 -0.517"/>
                              <feature name="H-L5-B3-U" position="0.966 0.000 0.523"/>
                              <feature name="H-L5-TIP" position="1.992 0.000 0.000"/>
                              <joint name="EN02" position="1.931198 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                    </joint>
                  </joint>
                </joint>
              </joint>
              <joint name="RCLR" position="9.714019 2.272437 2.343706" rotation="-0.445290 -0.513540 0.554529 0.480095">
                <feature name="A-RST" position="14.385 0.000 -4.983"/>
                <joint name="RUPA" position="14.384660 0.000000 0.000000" rotation="0.001537 -0.340884 -0.007379 0.940075">
                  <feature name="A-RSI" position="4.620 -0.043 5.276"/>
                  <feature name="A-RSO" position="0.000 0.000 -4.816"/>
                  <feature name="A-RSF" position="0.000 -5.428 0.000"/>
                  <feature name="A-RSB" position="0.000 6.519 0.000"/>
                  <feature name="A-RUI" position="11.960 0.000 3.886"/>
                  <feature name="A-RUO" position="11.960 0.000 -3.618"/>
                  <feature name="A-RUF" position="11.960 -4.135 0.000"/>
                  <feature name="A-RUB" position="11.960 4.482 0.000"/>
                  <joint name="RLRA" position="23.920610 -0.000003 0.000001" rotation="0.655017 -0.242389 -0.261901 0.666039">
                    <feature name="A-REI" position="0.000 3.721 0.000"/>
                    <feature name="A-REO" position="0.000 -3.011 0.000"/>
                    <feature name="A-REF" position="0.000 0.000 5.453"/>
                    <feature name="A-REB" position="0.000 0.000 -3.213"/>
                    <feature name="A-RLI" position="11.505 3.284 0.000"/>
                    <feature name="A-RLO" position="11.505 -2.981 0.000"/>
                    <feature name="A-RLF" position="11.505 0.000 2.743"/>
                    <feature name="A-RLB" position="11.505 0.000 -3.195"/>
                    <joint name="RWRI" position="23.010281 -0.000001 0.000001" rotation="0.004495 -0.050040 0.022630 0.998481">
                      <feature name="A-RWI" position="0.000 1.776 0.000"/>
                      <feature name="A-RWO" position="0.000 -1.545 0.000"/>
                      <feature name="A-RWF" position="0.000 0.000 2.340"/>
                      <feature name="A-RWB" position="0.000 0.000 -2.406"/>
                      <feature name="H-RR" position="6.091 -0.840 1.548"/>
                      <feature name="H-RU" position="6.065 -0.870 -1.774"/>
                      <feature name="H-RP" position="5.949 1.621 0.000"/>
                      <feature name="H-RD" position="5.949 -1.119 0.000"/>
                      <joint name="RTH1" position="3.592999 0.335755 2.363045" rotation="-0.185558 -0.469606 0.317199 0.802760">
                        <feature name="H-R1-J1-P" position="0.000 2.763 0.000"/>
                        <feature name="H-R1-J1-D" position="0.000 -1.215 0.000"/>
                        <feature name="H-R1-J1-R" position="0.000 0.000 1.884"/>
                        <feature name="H-R1-J1-U" position="-0.611 -1.139 -2.011"/>
                        <feature name="H-R1-B1-P" position="1.500 2.221 0.000"/>
                        <feature name="H-R1-B1-D" position="1.500 -1.299 0.000"/>
                        <feature name="H-R1-B1-R" position="1.500 0.000 1.555"/>
                        <feature name="H-R1-B1-U" position="2.179 0.929 -2.282"/>
                        <joint name="RTH2" position="3.000852 0.000000 0.000000" rotation="0.119729 0.161591 -0.112340 0.973105">
                          <feature name="H-R1-J2-P" position="0.000 1.147 0.000"/>
                          <feature name="H-R1-J2-D" position="0.000 -1.256 0.000"/>
                          <feature name="H-R1-J2-R" position="0.000 0.000 0.946"/>
                          <feature name="H-R1-J2-U" position="0.000 0.000 -2.778"/>
                          <feature name="H-R1-B2-P" position="1.756 0.949 0.000"/>
                          <feature name="H-R1-B2-D" position="1.756 -0.789 0.000"/>
                          <feature name="H-R1-B2-R" position="1.756 0.000 0.552"/>
                          <feature name="H-R1-B2-U" position="1.756 0.000 -1.317"/>
                          <joint name="RTH3" position="3.511040 0.000000 0.000000" rotation="0.087875 0.143326 0.026874 0.985400">
                            <feature name="H-R1-J3-P" position="0.000 0.739 0.000"/>
                            <feature name="H-R1-J3-D" position="0.000 -0.596 0.000"/>
                            <feature name="H-R1-J3-R" position="0.000 0.000 0.398"/>
                            <feature name="H-R1-J3-U" position="0.000 0.000 -1.316"/>
                            <feature name="H-R1-B3-P" position="1.368 0.826 0.000"/>
                            <feature name="H-R1-B3-D" position="1.368 -0.623 0.000"/>
                            <feature name="H-R1-B3-R" position="1.368 0.000 0.236"/>
                            <feature name="H-R1-B3-U" position="1.368 0.000 -1.065"/>
                            <feature name="H-R1-TIP" position="2.850 0.000 0.000"/>
                            <joint name="EN07" position="2.735961 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="RMC2" position="3.099228 0.188929 0.307749" rotation="-0.280251 0.033600 -0.845412 -0.453442">
                        <joint name="RIF1" position="-1.663834 -5.141016 4.850626" rotation="0.306133 -0.004270 0.751683 -0.584155">
                          <feature name="H-R2-J1-P" position="0.000 1.547 0.000"/>
                          <feature name="H-R2-J1-D" position="0.000 -0.356 0.000"/>
                          <feature name="H-R2-J1-R" position="0.000 0.000 0.537"/>
                          <feature name="H-R2-J1-U" position="-0.012 -0.139 -0.892"/>
                          <feature name="H-R2-B1-P" position="1.254 1.480 0.000"/>
                          <feature name="H-R2-B1-D" position="1.254 -0.316 0.000"/>
                          <feature name="H-R2-B1-R" position="1.254 0.000 0.511"/>
                          <feature name="H-R2-B1-U" position="1.254 0.000 -0.821"/>
                          <joint name="RIF2" position="2.507682 0.000000 0.000000" rotation="0.036902 0.036583 0.103455 0.993276">
                            <feature name="H-R2-J2-P" position="0.000 1.402 0.000"/>
                            <feature name="H-R2-J2-D" position="0.000 -0.366 0.000"/>
                            <feature name="H-R2-J2-R" position="0.000 0.000 0.586"/>
                            <feature name="H-R2-J2-U" position="0.000 0.000 -0.898"/>
                            <feature name="H-R2-B2-P" position="1.119 1.347 0.000"/>
                            <feature name="H-R2-B2-D" position="1.119 -0.318 0.000"/>
                            <feature name="H-R2-B2-R" position="1.119 0.000 0.559"/>
                            <feature name="H-R2-B2-U" position="1.119 0.000 -0.792"/>
                            <joint name="RIF3" position="2.238751 0.000000 0.000000" rotation="-0.019943 -0.010655 -0.065599 -0.997590">
                              <feature name="H-R2-J3-P" position="0.000 1.190 0.000"/>
                              <feature name="H-R2-J3-D" position="0.000 -0.350 0.000"/>
                              <feature name="H-R2-J3-R" position="0.000 0.000 0.562"/>
                              <feature name="H-R2-J3-U" position="0.000 0.000 -0.768"/>
                              <feature name="H-R2-B3-P" position="1.316 0.934 0.000"/>
                              <feature name="H-R2-B3-D" position="1.316 -0.293 0.000"/>
                              <feature name="H-R2-B3-R" position="1.316 0.000 0.606"/>
                              <feature name="H-R2-B3-U" position="1.316 0.000 -0.752"/>
                              <feature name="H-R2-TIP" position="2.614 0.000 0.000"/>
                              <joint name="EN08" position="2.632692 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="RMC3" position="3.099228 0.188929 0.307749" rotation="-0.003132 0.022598 -0.013777 0.999645">
                        <joint name="RMF1" position="6.824684 0.000012 -0.000005" rotation="0.028216 0.049338 0.185847 0.980933">
                          <feature name="H-R3-J1-P" position="0.010 -0.166 0.426"/>
                          <feature name="H-R3-J1-D" position="0.000 -0.348 0.000"/>
                          <feature name="H-R3-J1-R" position="0.000 0.000 0.686"/>
                          <feature name="H-R3-J1-U" position="0.000 0.000 -0.849"/>
                          <feature name="H-R3-B1-P" position="1.572 -0.030 -0.482"/>
                          <feature name="H-R3-B1-D" position="1.645 -0.264 0.000"/>
                          <feature name="H-R3-B1-R" position="1.645 0.000 0.563"/>
                          <feature name="H-R3-B1-U" position="1.645 0.000 -0.524"/>
                          <joint name="RMF2" position="3.289490 0.000000 0.000000" rotation="0.006758 -0.026247 0.053047 0.998224">
                            <feature name="H-R3-J2-P" position="0.000 1.414 0.000"/>
                            <feature name="H-R3-J2-D" position="0.000 -0.351 0.000"/>
                            <feature name="H-R3-J2-R" position="0.000 0.000 0.816"/>
                            <feature name="H-R3-J2-U" position="0.000 0.000 -0.642"/>
                            <feature name="H-R3-B2-P" position="1.344 1.331 0.000"/>
                            <feature name="H-R3-B2-D" position="1.344 -0.265 0.000"/>
                            <feature name="H-R3-B2-R" position="1.344 0.000 0.635"/>
                            <feature name="H-R3-B2-U" position="1.344 0.000 -0.505"/>
                            <joint name="RMF3" position="2.688554 0.000000 0.000000" rotation="0.008671 0.020618 0.065146 0.997625">
                              <feature name="H-R3-J3-P" position="0.000 1.082 0.000"/>
                              <feature name="H-R3-J3-D" position="0.000 -0.311 0.000"/>
                              <feature name="H-R3-J3-R" position="0.000 0.000 0.658"/>
                              <feature name="H-R3-J3-U" position="0.000 0.000 -0.583"/>
                              <feature name="H-R3-B3-P" position="1.312 0.892 0.000"/>
                              <feature name="H-R3-B3-D" position="1.312 -0.272 0.000"/>
                              <feature name="H-R3-B3-R" position="1.312 0.000 0.779"/>
                              <feature name="H-R3-B3-U" position="1.312 0.000 -0.619"/>
                              <feature name="H-R3-TIP" position="2.482 0.000 0.000"/>
                              <joint name="EN09" position="2.624982 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="RMC4" position="3.573925 0.335074 -1.753488" rotation="-0.007357 0.010976 -0.030709 0.999441">
                        <joint name="RRF1" position="5.806088 0.000000 0.000001" rotation="0.014405 0.143681 0.185743 0.971930">
                          <feature name="H-R4-J1-P" position="-0.144 -0.093 0.392"/>
                          <feature name="H-R4-J1-D" position="0.000 -0.345 0.000"/>
                          <feature name="H-R4-J1-R" position="0.000 0.000 0.593"/>
                          <feature name="H-R4-J1-U" position="0.000 0.000 -0.861"/>
                          <feature name="H-R4-B1-P" position="1.408 -0.128 0.347"/>
                          <feature name="H-R4-B1-D" position="1.443 -0.257 0.000"/>
                          <feature name="H-R4-B1-R" position="1.443 0.000 0.558"/>
                          <feature name="H-R4-B1-U" position="1.443 0.000 -0.616"/>
                          <joint name="RRF2" position="2.886630 0.000000 0.000000" rotation="-0.002276 -0.034325 0.065076 0.997287">
                            <feature name="H-R4-J2-P" position="0.000 1.280 0.000"/>
                            <feature name="H-R4-J2-D" position="0.000 -0.334 0.000"/>
                            <feature name="H-R4-J2-R" position="0.000 0.000 0.702"/>
                            <feature name="H-R4-J2-U" position="0.000 0.000 -0.636"/>
                            <feature name="H-R4-B2-P" position="1.204 1.175 0.000"/>
                            <feature name="H-R4-B2-D" position="1.204 -0.293 0.000"/>
                            <feature name="H-R4-B2-R" position="1.204 0.000 0.559"/>
                            <feature name="H-R4-B2-U" position="1.204 0.000 -0.606"/>
                            <joint name="RRF3" position="2.408647 0.000000 0.000000" rotation="-0.001689 0.030373 0.054512 0.998050">
                              <feature name="H-R4-J3-P" position="0.000 1.051 0.000"/>
                              <feature name="H-R4-J3-D" position="0.000 -0.278 0.000"/>
                              <feature name="H-R4-J3-R" position="0.000 0.000 0.518"/>
                              <feature name="H-R4-J3-U" position="0.000 0.000 -0.641"/>
                              <feature name="H-R4-B3-P" position="1.299 0.863 0.000"/>
                              <feature name="H-R4-B3-D" position="1.299 -0.250 0.000"/>
                              <feature name="H-R4-B3-R" position="1.299 0.000 0.677"/>
                              <feature name="H-R4-B3-U" position="1.299 0.000 -0.686"/>
                              <feature name="H-R4-TIP" position="2.592 0.000 0.000"/>
                              <joint name="EN10" position="2.598517 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                      <joint name="RMC5" position="3.573925 0.335074 -1.753488" rotation="0.000671 0.185156 0.011189 0.982645">
                        <joint name="RPF1" position="5.237720 0.000000 0.000000" rotation="-0.029705 0.031751 0.185618 0.981660">
                          <feature name="H-R5-J1-P" position="-0.005 0.169 -0.658"/>
                          <feature name="H-R5-J1-D" position="0.000 -0.345 0.000"/>
                          <feature name="H-R5-J1-R" position="0.032 -0.301 0.525"/>
                          <feature name="H-R5-J1-U" position="0.000 0.000 -0.558"/>
                          <feature name="H-R5-B1-P" position="1.035 1.101 0.000"/>
                          <feature name="H-R5-B1-D" position="1.035 -0.344 0.000"/>
                          <feature name="H-R5-B1-R" position="1.035 0.000 0.607"/>
                          <feature name="H-R5-B1-U" position="1.035 0.000 -0.593"/>
                          <joint name="RPF2" position="2.069262 0.000000 0.000000" rotation="-0.012333 -0.033350 0.077624 0.996348">
                            <feature name="H-R5-J2-P" position="0.000 1.033 0.000"/>
                            <feature name="H-R5-J2-D" position="0.000 -0.358 0.000"/>
                            <feature name="H-R5-J2-R" position="0.000 0.000 0.635"/>
                            <feature name="H-R5-J2-U" position="0.000 0.000 -0.571"/>
                            <feature name="H-R5-B2-P" position="0.759 0.915 0.000"/>
                            <feature name="H-R5-B2-D" position="0.759 -0.349 0.000"/>
                            <feature name="H-R5-B2-R" position="0.759 0.000 0.545"/>
                            <feature name="H-R5-B2-U" position="0.759 0.000 -0.560"/>
                            <joint name="RPF3" position="1.517127 0.000000 0.000000" rotation="0.001160 0.012813 -0.008417 0.999882">
                              <feature name="H-R5-J3-P" position="0.000 0.785 0.000"/>
                              <feature name="H-R5-J3-D" position="0.000 -0.346 0.000"/>
                              <feature name="H-R5-J3-R" position="0.000 0.000 0.521"/>
                              <feature name="H-R5-J3-U" position="0.000 0.000 -0.590"/>
                              <feature name="H-R5-B3-P" position="0.966 0.761 0.000"/>
                              <feature name="H-R5-B3-D" position="0.966 -0.189 0.000"/>
                              <feature name="H-R5-B3-R" position="0.966 0.000 0.525"/>
                              <feature name="H-R5-B3-U" position="0.966 0.000 -0.579"/>
                              <feature name="H-R5-TIP" position="1.992 0.000 0.000"/>
                              <joint name="EN11" position="1.931198 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
                            </joint>
                          </joint>
                        </joint>
                      </joint>
                    </joint>
                  </joint>
                </joint>
              </joint>
            </joint>
          </joint>
        </joint>
        <joint name="LTHG" position="-0.660419 -9.924665 7.273689" rotation="0.007866 -0.703997 -0.707063 0.066239">
          <joint name="LCLF" position="38.749989 0.000001 -0.000001" rotation="0.005910 -0.007797 -0.060659 0.998111">
            <joint name="LFOT" position="39.904587 -0.000002 -0.000001" rotation="-0.032557 -0.024762 0.543992 0.838093">
              <joint name="EN12" position="6.640982 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
            </joint>
          </joint>
        </joint>
        <joint name="RTHG" position="-0.660419 9.924665 7.273689" rotation="-0.007866 -0.703997 0.707063 0.066239">
          <joint name="RCLF" position="38.749989 0.000000 0.000000" rotation="0.005910 0.007797 -0.060659 -0.998111">
            <joint name="RFOT" position="39.904587 -0.000001 -0.000001" rotation="-0.032557 0.024762 0.543992 -0.838093">
              <joint name="EN13" position="6.640982 0.000000 0.000000" rotation="0.000000 0.000000 0.000000 1.000000"/>
            </joint>
          </joint>
        </joint>
      </joint>
    </skeleton>
  </avatar>
</avatarStaticData>
