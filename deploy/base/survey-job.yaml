# A survey analysed in shards: index i of the Job (JOB_COMPLETION_INDEX, 0 to completions - 1)
# takes every SHARDS-th file of the survey volume starting at file i (files in byte order of
# their names, at the top of the volume; dot-files and directories skipped: for a flat survey the
# files, in the order, that `ridespec analyze /survey` would take, which also recurses), runs
#   ridespec analyze --jobs ANALYZE_JOBS FILE...
# which writes one JSON line per input with its `source` (NDJSON), and keeps its output as
# shard-<i>.ndjson on the results volume (written as .partial, renamed when the batch ends).
# The shards together hold every file exactly once.
#
# It is created suspended: copy the survey into the `ridespec-survey` claim (and make the
# `ridespec-results` claim, ReadWriteMany), then
#   kubectl patch job ridespec-survey --type merge -p '{"spec":{"suspend":false}}'
# A Job's template cannot change once created: delete the Job to run it again.
#
# Exit 2 (a bad input, whose error line is in the output, or bad flags) fails that index at
# once: running it again gives the same answer. Other failures (out of memory, a lost node) are
# retried twice per index; evictions do not count.
apiVersion: batch/v1
kind: Job
metadata:
  name: ridespec-survey
  labels:
    app.kubernetes.io/name: ridespec
    app.kubernetes.io/component: survey
spec:
  suspend: true
  completionMode: Indexed
  completions: 8
  parallelism: 4
  backoffLimitPerIndex: 2
  podFailurePolicy:
    rules:
      - action: FailIndex
        onExitCodes:
          containerName: analyze
          operator: In
          values: [2]
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
            status: "True"
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ridespec
        app.kubernetes.io/component: survey
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: analyze
          image: ridespec:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              : "${JOB_COMPLETION_INDEX:?}" "${SHARDS:?}" "${ANALYZE_JOBS:?}"
              : "${SURVEY_DIR:?}" "${RESULTS_DIR:?}"
              out="$RESULTS_DIR/shard-$JOB_COMPLETION_INDEX.ndjson"
              set --
              k=0
              for f in "$SURVEY_DIR"/*; do
                [ -f "$f" ] || continue
                if [ $((k % SHARDS)) -eq "$JOB_COMPLETION_INDEX" ]; then set -- "$@" "$f"; fi
                k=$((k + 1))
              done
              echo "shard $JOB_COMPLETION_INDEX of $SHARDS: $# of $k files" >&2
              status=0
              if [ "$#" -gt 0 ]; then
                ridespec analyze --jobs "$ANALYZE_JOBS" "$@" >"$out.partial" || status=$?
              else
                : >"$out.partial"
              fi
              mv "$out.partial" "$out"
              exit "$status"
          env:
            # spec.completions: the shards the survey is cut into.
            - name: SHARDS
              value: "8"
            # Files analysed at once: the CPU limit in whole cores.
            - name: ANALYZE_JOBS
              valueFrom:
                resourceFieldRef:
                  resource: limits.cpu
                  divisor: "1"
            - name: SURVEY_DIR
              value: /survey
            - name: RESULTS_DIR
              value: /results
            - name: LC_ALL
              value: C
          resources:
            # Memory: the batch holds ANALYZE_JOBS inputs at once, so size it for that many of the largest.
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            runAsUser: 10001
            runAsGroup: 10001
            capabilities:
              drop: ["ALL"]
            seccompProfile:
              type: RuntimeDefault
          volumeMounts:
            - name: survey
              mountPath: /survey
              readOnly: true
            - name: results
              mountPath: /results
      volumes:
        - name: survey
          persistentVolumeClaim:
            claimName: ridespec-survey
            readOnly: true
        - name: results
          persistentVolumeClaim:
            claimName: ridespec-results
