# A K × B_t gain study of trial B as a Kubernetes Indexed Job: each of the
# `completions` pods computes one shard (a contiguous block of rows) of the
# sweep into the shared volume, and
#   cat /results/shard-*.csv > sweep.csv
# afterwards is the whole sweep, byte for byte (shard 1 holds the header).
# The image is any image with the `forcetrack` binary on PATH (build it with
# `cargo build --release -p forcetrack-cli`); the claim `forcetrack-results`
# is a volume the pods can all write. Keep SHARDS equal to `completions`.
apiVersion: batch/v1
kind: Job
metadata:
  name: forcetrack-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: forcetrack:latest
          env:
            - name: SHARDS
              value: "8"
            - name: RESULTS
              value: /results
          command: ["/bin/sh", "-c"]
          args:
            - >-
              shard=$((JOB_COMPLETION_INDEX + 1)) &&
              forcetrack sweep --x k=5:100:64 --y bt=0.5:10:64 --threads 2
              --shard "$shard/$SHARDS"
              --output "$RESULTS/shard-$(printf '%03d' "$shard").csv"
          resources:
            requests:
              cpu: "2"
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: forcetrack-results
