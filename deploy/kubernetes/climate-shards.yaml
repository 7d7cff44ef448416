# A design's climate as a Kubernetes Indexed Job: pod k (JOB_COMPLETION_INDEX, 0-based)
# evaluates shard k+1 of N of the profiles into a volume every pod mounts; then
# `aerostat climate --merge /data/climate` (or any Parquet reader) combines the parts. Set N
# in both `completions` and AEROSTAT_SHARDS; the profiles (an IGRA 2 file, a folder, a long
# table) on the same volume. The image is yours: any image with the aerostat binary on its
# PATH. A failed pod is retried (backoffLimitPerIndex) and never leaves a partial part.
#
#   kubectl apply -f deploy/kubernetes/climate-shards.yaml
#   kubectl wait --for=condition=complete job/aerostat-climate --timeout=1h
apiVersion: batch/v1
kind: Job
metadata:
  name: aerostat-climate
spec:
  completionMode: Indexed
  completions: 100
  parallelism: 50
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: climate
          image: registry.example.org/aerostat:latest
          env:
            - name: AEROSTAT_SHARDS
              value: "100"
            - name: AEROSTAT_CLIMATE_ARGS
              value: "--profiles /data/profiles/era5-long.parquet --d-m 8 --l-m 3000 --min-altitude-m 2000"
            - name: RAYON_NUM_THREADS
              value: "2"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              i=$((JOB_COMPLETION_INDEX + 1)) &&
              aerostat climate $AEROSTAT_CLIMATE_ARGS --shard "$i/$AEROSTAT_SHARDS"
              -o "/data/climate/part-$i-of-$AEROSTAT_SHARDS.parquet"
          resources:
            requests: {cpu: "2", memory: 512Mi}
            limits: {cpu: "2", memory: 1Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: aerostat-data   # ReadWriteMany, shared by every pod
