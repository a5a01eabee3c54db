// Why something in the deploy view was refused, under what it concerns.
export function ProblemNote({ text, testId, dataKey }: { text: string | undefined; testId: string; dataKey?: string | undefined }) {
  if (text === undefined) return null;
  return (
    <div className="problem" role="alert" data-testid={testId} data-key={dataKey}>
      {text}
    </div>
  );
}
