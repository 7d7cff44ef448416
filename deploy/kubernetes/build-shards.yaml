# The design database as a Kubernetes Indexed Job: pod k (JOB_COMPLETION_INDEX, 0-based)
# builds shard k+1 of N into a volume every pod mounts; any aerostat reader then takes the
# directory as one database. Set N in both `completions` and AEROSTAT_SHARDS; `parallelism`
# is how many pods run at once. The image is yours: any image with the aerostat binary
# (`cargo install --path .`) on its PATH. A failed pod is retried (backoffLimitPerIndex) and,
# since every shard is written to a temporary file and renamed, never leaves a partial shard.
#
#   kubectl apply -f deploy/kubernetes/build-shards.yaml
#   kubectl wait --for=condition=complete job/aerostat-db --timeout=1h
apiVersion: batch/v1
kind: Job
metadata:
  name: aerostat-db
spec:
  completionMode: Indexed
  completions: 100
  parallelism: 50
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: build
          image: registry.example.org/aerostat:latest
          env:
            - name: AEROSTAT_SHARDS
              value: "100"
            - name: AEROSTAT_BUILD_ARGS
              value: "--d-step-m 0.001 --length-samples 201"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              i=$((JOB_COMPLETION_INDEX + 1)) &&
              aerostat build $AEROSTAT_BUILD_ARGS --shard "$i/$AEROSTAT_SHARDS" --threads 2
              -o "/data/shards/shard-$i-of-$AEROSTAT_SHARDS.parquet"
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: aerostat-data   # ReadWriteMany, shared by every pod
