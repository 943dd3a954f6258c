*KEYWORD
$ The paper's glass (Cao et al. 2021, Table 1) in g, cm, us (stress in Mbar),
$ free format; the units are not stated in the file:
$ crater --import-keyword prm/verification/keyword/table1_g-cm-us.k --units g-cm-us
*MAT_110
$ MID, RO, G, A, B, C, M, N
2, 2.53, 0.304, 0.93, 0.088, 0.003, 0.35, 0.77
$ EPS0, T, SFMAX, HEL, PHEL, BETA
1.0e-6, 0.0015, 0.5, 0.0595, 0.0292, 1.0
$ D1, D2, K1, K2, K3, FS
0.053, 0.85, 0.454, -1.38, 2.90, -1.0
*END
