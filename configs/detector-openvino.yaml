# The detector on OpenVINO (x86 CPUs): bf16 where the CPU has AMX / AVX-512 bf16, else fp32.
# Needs the openvino extra (pip install '.[openvino]'). Used for the evaluation figures in docs/results.md.
detector:
  backend: openvino
  precision: auto
  threshold: 0.999
