name: bad
processes:
  - executable: msl_probe_sub
    name: twin

  - executable: msl_probe_pub
    name: twin
