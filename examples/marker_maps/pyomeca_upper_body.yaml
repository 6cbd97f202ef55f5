# The pyomeca box-handling recording (../shared/data/pyomeca/markers_analogs.c3d, markers.trc):
# 43 markers on the pelvis, the trunk and the right arm of a seated person, and 8 on the box.
# Names are French/anatomical; the ones with a Plug-in-Gait counterpart map onto it, the rest
# (scapula and clavicle clusters, arm and forearm clusters, hand, box) are not used.
markers:
  ASISr: RASI        # anterior superior iliac spines
  ASISl: LASI
  PSISr: RPSI        # posterior superior iliac spines
  PSISl: LPSI
  T1: C7             # T1 spinous process, next to C7
  T10: T10
  STER: CLAV         # sternal notch (Plug-in-Gait's CLAV is the jugular notch)
  XIPH: STRN         # xiphoid process
  ACRO_tip: RSHO     # acromion
  EPICl: RELB        # lateral epicondyle
  STYLr: RWRA        # radial styloid
  STYLu: RWRB        # ulnar styloid
  INDEX: RFIN        # second metacarpal head
ignore: [gauche_ext, gauche_int, droite_int, droite_ext, avant_gauche, avant_droit,
         arriere_droit, arriere_gauche, STERr, STERl, CLAV_SC, CLAVm, CLAV_ant, CLAV_post,
         CLAVl, CLAV_AC, SCAP_AA, SCAPl, SCAPm, SCAP_CP, SCAP_RS, SCAP_SA, SCAP_IA, DELT,
         ARMl, ARMm, ARMp_up, ARMp_do, EPICm, LARMm, LARMl, LARM_elb, LARM_ant, STYLr_up,
         WRIST, LASTC, MEDH, LATH]
