name: bad
processes:
  - name: sub
    executable: msl_probe_sub
    params: {timeout_s: 600}
    # a typo:
    respwan: on-failure
