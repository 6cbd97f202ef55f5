# kineticstoolkit's walk.c3d (../shared/data/kineticstoolkit/walk.c3d): Plug-in-Gait lower-body
# markers, plus the model outputs Vicon writes beside them (segment origins and axes, joint
# centres), which are not on the body.
markers:
  LASI: LASI
  RASI: RASI
  LPSI: LPSI
  RPSI: RPSI
  LTHI: LTHI
  RTHI: RTHI
  LKNE: LKNE
  RKNE: RKNE
  LTIB: LTIB
  RTIB: RTIB
  LANK: LANK
  RANK: RANK
  LHEE: LHEE
  RHEE: RHEE
  LTOE: LTOE
  RTOE: RTOE
ignore: [PELO, PELA, PELL, PELP, LFEO, LFEA, LFEL, LFEP, LTIO, LTIA, LTIL, LTIP, LFOO, LFOA,
         LFOL, LFOP, LTOO, LTOA, LTOL, LTOP, RFEO, RFEA, RFEL, RFEP, RTIO, RTIA, RTIL, RTIP,
         RFOO, RFOA, RFOL, RFOP, RTOO, RTOA, RTOL, RTOP, LTHI2, RTHI2, LKJC, RKJC, LAJC, RAJC]
